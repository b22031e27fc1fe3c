#include "engine/detect/model_files.h"

#include <system_error>

#include "engine/core/error.h"

namespace panopose {

const char* ToString(BlazePoseVariant v) {
  switch (v) {
    case BlazePoseVariant::kLite: return "lite";
    case BlazePoseVariant::kFull: return "full";
    case BlazePoseVariant::kHeavy: return "heavy";
  }
  return "?";
}

BlazePoseVariant BlazePoseVariantFromString(const std::string& s) {
  for (auto v : {BlazePoseVariant::kLite, BlazePoseVariant::kFull, BlazePoseVariant::kHeavy})
    if (s == ToString(v)) return v;
  throw Error("unknown BlazePose variant \"" + s + "\" (expected lite, full or heavy)");
}

std::filesystem::path MediaPipeModelDir(const std::filesystem::path& cache_dir) {
  return cache_dir / "models" / kMediaPipePoseDir;
}

std::filesystem::path BlazePoseModelPath(const std::filesystem::path& cache_dir, BlazePoseVariant v) {
  return MediaPipeModelDir(cache_dir) / (std::string("pose_landmark_") + ToString(v) + ".onnx");
}

std::string FetchModelsHint() {
  return std::string("Run scripts/fetch_models.sh (it runs `npm pack ") + kMediaPipePosePackage +
         "` into the cache directory and converts the models; set PANOPOSE_CACHE_DIR to use "
         "another cache).";
}

void RequireModelFile(const std::filesystem::path& file, const std::string& what, const std::string& how) {
  std::error_code ec;
  const bool ok = std::filesystem::is_regular_file(file, ec) && std::filesystem::file_size(file, ec) > 0;
  if (!ok) throw Error(what + " model file " + file.string() + " is missing. " + how);
}

}  // namespace panopose
