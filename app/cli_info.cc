#include <iostream>
#include <memory>

#include "app/cli.h"
#include "engine/session/project.h"

namespace panopose::cli {

void RegisterInfo(CLI::App& app, Registry& reg) {
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand("info", "Print a summary of a project file");
  sub->add_option("project", *path, "Project file (.panopose.json)")->required();
  sub->add_flag("--json", *json, "Print the normalised project JSON instead");
  reg.Add(sub, [path, json]() {
    const Project p = LoadProject(*path);
    if (*json) std::cout << ProjectToJson(p).dump(2) << "\n";
    else std::cout << DescribeProject(p);
    return 0;
  });
}

}  // namespace panopose::cli
