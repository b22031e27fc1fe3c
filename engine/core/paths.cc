#include "engine/core/paths.h"

#include <cstdlib>

#include "engine/core/error.h"

namespace panopose {

std::filesystem::path CacheDir() {
  namespace fs = std::filesystem;
  fs::path dir;
  if (const char* p = std::getenv("PANOPOSE_CACHE_DIR"); p && *p) dir = p;
  else if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) dir = fs::path(x) / "panopose";
  else if (const char* h = std::getenv("HOME"); h && *h) dir = fs::path(h) / ".cache" / "panopose";
  else dir = fs::temp_directory_path() / "panopose-cache";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir.string() + ": cannot create cache directory: " + ec.message());
  return dir;
}

}  // namespace panopose
