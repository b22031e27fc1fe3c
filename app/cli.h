// The command-line front end: each subcommand registers itself on the CLI11 app.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace panopose {
struct Project;
struct PersonFit;
struct FitOptions;
}  // namespace panopose

namespace panopose::cli {

// A subcommand's action, run after parsing when the subcommand was given.
using Action = std::function<int()>;

struct Registry {
  std::vector<std::pair<CLI::App*, Action>> commands;
  void Add(CLI::App* sub, Action action) { commands.emplace_back(sub, std::move(action)); }
};

// The shared `panopose bench` parent: benchmarks register as `bench <name>` under
// it (created on first use, so any number of modules can add one).
inline CLI::App* BenchCommand(CLI::App& app) {
  for (CLI::App* sub : app.get_subcommands([](CLI::App* s) { return s->get_name() == "bench"; }))
    return sub;
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks: print a table of measured numbers");
  bench->require_subcommand(1);
  return bench;
}

// Writes results.skeletons (the fit settings, the --set overrides as
// settings.overrides, and every person) and, when `export_dir` is not empty,
// BVH/CSV/JSON/TRC per person into it (relative to the project). Returns the
// skeletons file. Shared by `fit` and `run` (cli_fit.cc).
std::filesystem::path WriteFitOutputs(const Project& project, const std::vector<PersonFit>& fits,
                                      const std::string& export_dir, const std::vector<std::string>& overrides);

// `--set key=value` of `fit`, `run` and `bench fit`: one FitOptions override
// (cli_fit.cc; an unknown key or a bad value is an Error naming it).
void ApplyFitOverride(const std::string& kv, FitOptions* o);

void RegisterInfo(CLI::App& app, Registry& reg);
void RegisterDetect(CLI::App& app, Registry& reg);  // detect, bench detect
void RegisterFit(CLI::App& app, Registry& reg);  // fit, eval-pose, bench fit
void RegisterTrack(CLI::App& app, Registry& reg);  // track, bench track
void RegisterRun(CLI::App& app, Registry& reg);    // run (detect + track + fit)
void RegisterEval(CLI::App& app, Registry& reg);   // eval (tracking)
void RegisterSync(CLI::App& app, Registry& reg);   // sync (motion-energy estimate)
void RegisterSynth(CLI::App& app, Registry& reg);
void RegisterBenchSynth(CLI::App& app, Registry& reg);
void RegisterBenchVideo(CLI::App& app, Registry& reg);

}  // namespace panopose::cli
