// Where a project's result files live: the paths in its `results` section, or the
// defaults every tool uses when those are empty (results/tracks.json and
// results/skeletons.json beside the project). One definition for the CLI and the GUI.
#pragma once

#include <filesystem>

#include "engine/session/project.h"

namespace panopose {

inline constexpr const char* kDefaultTracksFile = "results/tracks.json";
inline constexpr const char* kDefaultSkeletonsFile = "results/skeletons.json";

// Absolute (resolved against the project's folder).
std::filesystem::path TracksResultPath(const Project& project);
std::filesystem::path SkeletonsResultPath(const Project& project);

}  // namespace panopose
