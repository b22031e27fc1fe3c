// Where the detector's model files live, and the message that says how to get them.
//
// Converted MediaPipe models: <cache>/models/mediapipe-pose-0.5.1675469404/ (cache =
// CacheDir(), i.e. $PANOPOSE_CACHE_DIR or ~/.cache/panopose), written by
// scripts/fetch_models.sh. Nothing here downloads anything.
#pragma once

#include <filesystem>
#include <string>

namespace panopose {

constexpr const char* kMediaPipePosePackage = "@mediapipe/pose@0.5.1675469404";
constexpr const char* kMediaPipePoseDir = "mediapipe-pose-0.5.1675469404";

enum class BlazePoseVariant { kLite, kFull, kHeavy };
const char* ToString(BlazePoseVariant v);
BlazePoseVariant BlazePoseVariantFromString(const std::string& s);  // throws

// <cache>/models/mediapipe-pose-0.5.1675469404 (not created).
std::filesystem::path MediaPipeModelDir(const std::filesystem::path& cache_dir);
// .../pose_landmark_<variant>.onnx
std::filesystem::path BlazePoseModelPath(const std::filesystem::path& cache_dir, BlazePoseVariant v);

// Throws Error("<what> model file <path> is missing. <how>") when `file` does not
// exist or is empty. `how` tells the user how to get it.
void RequireModelFile(const std::filesystem::path& file, const std::string& what, const std::string& how);
// The instruction for the converted MediaPipe models.
std::string FetchModelsHint();

}  // namespace panopose
