#include "engine/track/track_variants.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/core/error.h"

namespace panopose {
namespace {

using ::testing::HasSubstr;

TEST(TrackVariants, EveryListedNameAppliesAndChangesSomething) {
  const TrackerOptions defaults;
  for (const std::string& name : TrackerVariantNames()) {
    TrackerOptions o;
    ASSERT_NO_THROW(ApplyTrackerVariant(name, &o)) << name;
    if (name == "ours") continue;
    // Each ablation must differ from the default in at least one switch or weight.
    const bool changed =
        o.nearest_centroid_baseline != defaults.nearest_centroid_baseline ||
        o.appearance.phi_glo != defaults.appearance.phi_glo || o.appearance.phi_reg != defaults.appearance.phi_reg ||
        o.appearance.phi_loc != defaults.appearance.phi_loc || o.match.phi_scale != defaults.match.phi_scale ||
        o.track.phi_p != defaults.track.phi_p || o.track.phi_o != defaults.track.phi_o ||
        o.track.phi_d != defaults.track.phi_d || o.track.phi_a != defaults.track.phi_a ||
        o.agreement != defaults.agreement || o.triangulation_check != defaults.triangulation_check ||
        o.world_prediction != defaults.world_prediction || o.track.position_gate != defaults.track.position_gate ||
        o.match_interp.literal_loc != defaults.match_interp.literal_loc ||
        o.match_interp.literal_scale != defaults.match_interp.literal_scale ||
        o.track_interp.literal_height_prediction != defaults.track_interp.literal_height_prediction ||
        o.track_interp.literal_azimuth_prediction != defaults.track_interp.literal_azimuth_prediction ||
        o.track_interp.literal_reject != defaults.track_interp.literal_reject ||
        o.track_interp.occlusion_aware_height != defaults.track_interp.occlusion_aware_height ||
        o.reid != defaults.reid || o.single_camera_births != defaults.single_camera_births ||
        o.consolidate != defaults.consolidate || o.partial_floor != defaults.partial_floor ||
        o.merged_segments != defaults.merged_segments || o.floor_filter != defaults.floor_filter ||
        o.backward_fill != defaults.backward_fill || o.swap_repair != defaults.swap_repair ||
        o.swap_repair_transfer != defaults.swap_repair_transfer ||
        o.match.phi_height != defaults.match.phi_height || o.seed_partner != defaults.seed_partner ||
        o.restart_velocity != defaults.restart_velocity || o.readopt_partner != defaults.readopt_partner ||
        o.merged_noise_floor != defaults.merged_noise_floor || o.merge_duplicates != defaults.merge_duplicates ||
        o.swap_separation_since_doubt != defaults.swap_separation_since_doubt ||
        o.readopt_not_dropped != defaults.readopt_not_dropped || o.match.phi_extent != defaults.match.phi_extent ||
        o.consolidate_keeps_people != defaults.consolidate_keeps_people;
    EXPECT_TRUE(changed) << name;
  }
}

TEST(TrackVariants, PhiDSweepAndBadNames) {
  TrackerOptions o;
  ApplyTrackerVariant("phi_d=0.5", &o);
  EXPECT_DOUBLE_EQ(o.track.phi_d, 0.5);
  ApplyTrackerVariant("reid_gate=5.5", &o);
  EXPECT_DOUBLE_EQ(o.track.reid_gate, 5.5);
  ApplyTrackerVariant("swap_decay=0.97", &o);
  ApplyTrackerVariant("swap_threshold=8", &o);
  EXPECT_DOUBLE_EQ(o.swap_repair_decay, 0.97);
  EXPECT_DOUBLE_EQ(o.swap_repair_threshold, 8.0);
  try {
    ApplyTrackerVariant("reid_gate=-2", &o);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected reid_gate="));
  }
  for (const char* bad : {"phi_d=", "phi_d=x", "phi_d=-1", "phi_d=0.5x"}) {
    try {
      ApplyTrackerVariant(bad, &o);
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("expected phi_d=")) << bad;
    }
  }
  try {
    ApplyTrackerVariant("no-such-variant", &o);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown tracker variant 'no-such-variant'"));
    EXPECT_THAT(e.what(), HasSubstr("occlusion-aware-height"));
  }
}

}  // namespace
}  // namespace panopose
