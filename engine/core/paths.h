// Where panopose keeps generated data (the demo scene, converted models): a cache
// directory outside the source tree.
#pragma once

#include <filesystem>

namespace panopose {

// $PANOPOSE_CACHE_DIR, else $XDG_CACHE_HOME/panopose, else ~/.cache/panopose.
// Created on first use; throws Error when it cannot be created.
std::filesystem::path CacheDir();

}  // namespace panopose
