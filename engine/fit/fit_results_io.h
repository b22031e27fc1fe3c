// The fitted-skeleton result cache (the project's results.skeletons file):
// schema "panopose.skeletons", version 1 (docs/fitting.md). Saved atomically.
#pragma once

#include <filesystem>
#include <vector>

#include "engine/core/json_file.h"
#include "engine/fit/skeleton_fitter.h"

namespace panopose {

struct FitResults {
  double fps = 30.0;
  Json settings;  // the fit settings used (informational)
  std::vector<PersonFit> people;
};

Json FitResultsToJson(const FitResults& results);
// Errors name the source and the JSON pointer.
FitResults FitResultsFromJson(const JsonCursor& root);
void SaveFitResults(const FitResults& results, const std::filesystem::path& file);
FitResults LoadFitResults(const std::filesystem::path& file);

}  // namespace panopose
