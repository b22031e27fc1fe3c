// Named tracker variants for the baseline and ablation tables (docs/tracking.md):
// "ours", the nearest-centroid baseline, each cost term switched off, and each of
// the paper's formulas taken literally instead of as our cost.
#pragma once

#include <string>
#include <vector>

#include "engine/track/tracker.h"

namespace panopose {

// The ablation table's variants (`--variants all`). Also accepted, not listed:
// "backward-fill" and "no-seed-partner", which changes nothing without edits.
std::vector<std::string> TrackerVariantNames();
// Applies variant `name` to `options`; throws Error naming the known variants.
void ApplyTrackerVariant(const std::string& name, TrackerOptions* options);

}  // namespace panopose
