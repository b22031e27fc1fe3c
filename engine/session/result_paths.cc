#include "engine/session/result_paths.h"

namespace panopose {

std::filesystem::path TracksResultPath(const Project& p) {
  return p.Resolve(p.results.tracks.empty() ? std::filesystem::path(kDefaultTracksFile) : p.results.tracks);
}

std::filesystem::path SkeletonsResultPath(const Project& p) {
  return p.Resolve(p.results.skeletons.empty() ? std::filesystem::path(kDefaultSkeletonsFile) : p.results.skeletons);
}

}  // namespace panopose
