// The demo project a fresh install opens: a procedural preset (no shared data
// needed) generated once into the cache directory.
#pragma once

#include <filesystem>

#include "engine/synth/synth.h"

namespace panopose::synth {

// Preset and size of the demo (documented in docs/synth.md).
constexpr const char* kDemoPreset = "random-walk";
constexpr int kDemoWidth = 960;   // 960 x 480
constexpr int kDemoFrames = 300;

// Returns CacheDir()/demo-<version>/scene.panopose.json, generating it first when
// absent: rendered into a temporary sibling directory, then renamed into place, so
// an interrupted run never leaves a half-written demo. Throws Error.
std::filesystem::path EnsureDemoProject(const ProgressCallback& progress = {});

}  // namespace panopose::synth
