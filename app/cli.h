// The command-line front end: each subcommand registers itself on the CLI11 app.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace panopose::cli {

// A subcommand's action, run after parsing when the subcommand was given.
using Action = std::function<int()>;

struct Registry {
  std::vector<std::pair<CLI::App*, Action>> commands;
  void Add(CLI::App* sub, Action action) { commands.emplace_back(sub, std::move(action)); }
};

void RegisterInfo(CLI::App& app, Registry& reg);

}  // namespace panopose::cli
