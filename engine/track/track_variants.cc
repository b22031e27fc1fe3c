#include "engine/track/track_variants.h"

#include <stdexcept>
#include <string>

#include "engine/core/error.h"

namespace panopose {

std::vector<std::string> TrackerVariantNames() {
  return {"ours",          "baseline-nearest-centroid", "no-col-glo",        "no-col-reg",
          "no-col-loc",    "no-scale",                  "no-app-prev",       "no-app-first",
          "no-height",     "no-azimuth",                "no-agreement",      "no-triangulation-check",
          "no-world-prediction", "no-recovery",         "literal-col-loc",   "literal-scale",
          "literal-height-prediction", "literal-azimuth-prediction", "literal-reject",
          "occlusion-aware-height", "no-reid", "single-camera-births", "no-consolidation",
          "no-partial-floor", "no-merged-segments", "no-floor-filter", "no-backward-fill",
          "no-swap-repair", "no-swap-transfer", "no-height-agreement", "no-velocity-restart", "no-readopt",
          "no-merged-noise-floor", "no-duplicate-merge",
          "no-swap-separation-reset", "readopt-dropped", "no-extent", "consolidate-swaps-people"};
}

void ApplyTrackerVariant(const std::string& v, TrackerOptions* o) {
  if (v == "ours") return;
  // Weight sweeps: phi_d=<x> sets eq. 6's Phi_D, reid_gate=<x> the re-identification gate,
  // swap_decay=<x> / swap_threshold=<x> the swap repair's vote.
  for (const auto& [key, target] : {std::pair<std::string, double*>{"phi_d=", &o->track.phi_d},
                                    std::pair<std::string, double*>{"reid_gate=", &o->track.reid_gate},
                                    std::pair<std::string, double*>{"reid_margin=", &o->track.reid_margin},
                                    std::pair<std::string, double*>{"phi_height=", &o->match.phi_height},
                                    std::pair<std::string, double*>{"phi_extent=", &o->match.phi_extent},
                                    std::pair<std::string, double*>{"extent_min=", &o->match.extent_min_m},
                                    std::pair<std::string, double*>{"extent_max=", &o->match.extent_max_m},
                                    std::pair<std::string, double*>{"swap_decay=", &o->swap_repair_decay},
                                    std::pair<std::string, double*>{"swap_threshold=", &o->swap_repair_threshold}}) {
    if (v.rfind(key, 0) != 0) continue;
    try {
      size_t used = 0;
      const double x = std::stod(v.substr(key.size()), &used);
      if (used == v.size() - key.size() && x >= 0) {
        *target = x;
        return;
      }
    } catch (const std::exception&) {
    }
    throw Error("tracker variant '" + v + "': expected " + key + "<non-negative number>");
  }
  if (v == "baseline-nearest-centroid") o->nearest_centroid_baseline = true;
  else if (v == "no-col-glo") o->appearance.phi_glo = 0;
  else if (v == "no-col-reg") o->appearance.phi_reg = 0;
  else if (v == "no-col-loc") o->appearance.phi_loc = 0;
  else if (v == "no-scale") o->match.phi_scale = 0;
  else if (v == "no-app-prev") o->track.phi_p = 0;
  else if (v == "no-app-first") o->track.phi_o = 0;
  else if (v == "no-height") o->track.phi_d = 0;
  else if (v == "no-azimuth") o->track.phi_a = 0;
  else if (v == "no-agreement") o->agreement = false;
  else if (v == "no-triangulation-check") o->triangulation_check = false;
  else if (v == "no-world-prediction") o->world_prediction = false;
  else if (v == "no-recovery") o->track.position_gate = 0;
  else if (v == "literal-col-loc") o->match_interp.literal_loc = true;
  else if (v == "literal-scale") o->match_interp.literal_scale = true;
  else if (v == "literal-height-prediction") o->track_interp.literal_height_prediction = true;
  else if (v == "literal-azimuth-prediction") o->track_interp.literal_azimuth_prediction = true;
  else if (v == "literal-reject") o->track_interp.literal_reject = true;
  else if (v == "occlusion-aware-height") o->track_interp.occlusion_aware_height = true;
  else if (v == "no-reid") o->reid = false;
  else if (v == "single-camera-births") o->single_camera_births = true;
  else if (v == "no-consolidation") o->consolidate = false;
  else if (v == "no-partial-floor") o->partial_floor = 0.0;
  else if (v == "no-merged-segments") o->merged_segments = false;
  else if (v == "no-floor-filter") o->floor_filter = false;
  else if (v == "backward-fill") o->backward_fill = true;
  else if (v == "no-backward-fill") o->backward_fill = false;
  else if (v == "no-swap-repair") o->swap_repair = false;
  else if (v == "no-swap-transfer") o->swap_repair_transfer = false;
  else if (v == "no-height-agreement") o->match.phi_height = 0;
  else if (v == "no-seed-partner") o->seed_partner = false;
  else if (v == "no-velocity-restart") o->restart_velocity = false;
  else if (v == "no-readopt") o->readopt_partner = false;
  else if (v == "no-merged-noise-floor") o->merged_noise_floor = false;
  else if (v == "no-duplicate-merge") o->merge_duplicates = false;
  else if (v == "no-swap-separation-reset") o->swap_separation_since_doubt = false;
  else if (v == "readopt-dropped") o->readopt_not_dropped = false;
  else if (v == "no-extent") o->match.phi_extent = 0;
  else if (v == "consolidate-swaps-people") o->consolidate_keeps_people = false;
  else {
    std::string known;
    for (const auto& n : TrackerVariantNames()) known += (known.empty() ? "" : ", ") + n;
    throw Error("unknown tracker variant '" + v + "' (known: " + known + ", phi_d=<x>, reid_gate=<x>, reid_margin=<x>, phi_height=<x>, phi_extent=<x>, extent_min=<x>, extent_max=<x>, swap_decay=<x>, swap_threshold=<x>; with edits only: no-seed-partner)");
  }
}

}  // namespace panopose
