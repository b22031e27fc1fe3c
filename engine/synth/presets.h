// Built-in scene presets modelled on the paper's seven datasets (section 4), plus
// one driven by real CMU BVH clips. They are scene specs (docs/formats-scene.md)
// embedded in the binary.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "engine/core/json_file.h"

namespace panopose::synth {

struct PresetInfo {
  std::string name;
  std::string description;
  bool needs_shared_data = false;  // reads ../shared/data (the BVH clips)
};

std::vector<PresetInfo> ListPresets();
// The preset's JSON; "{shared_data}" in file paths is replaced by `shared_data_dir`.
// Throws Error for an unknown name (listing the known ones).
Json PresetJson(const std::string& name, const std::filesystem::path& shared_data_dir = {});

// Overrides applied on top of a spec's JSON before parsing (0 / empty: keep).
struct SpecOverrides {
  int width = 0;           // height = width / 2
  int frames = 0;
  int seed = -1;
  std::string detector_noise;
};
void ApplyOverrides(const SpecOverrides& o, Json* spec);

// $PANOPOSE_SHARED_DATA, else the first "<dir>/../shared/data" that exists for dir =
// the working directory or the running executable's directory and their parents.
// Empty when none is found.
std::filesystem::path FindSharedDataDir();

}  // namespace panopose::synth
