// panopose: with no subcommand, the GUI; with one, the headless CLI.
#include <filesystem>
#include <iostream>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "app/cli.h"
#include "engine/core/error.h"
#ifdef PANOPOSE_WITH_GUI
#include "ui/gui_main.h"
#endif

int main(int argc, char** argv) {
#if defined(__GLIBC__)
  // The fitter's solvers allocate and free their block matrices thousands of times
  // per clip. With glibc's defaults (a 128 KB trim threshold) each free of the heap's
  // top hands the pages back to the kernel and the next solve faults them in again:
  // measured as 7-13 % of `bench fit` (docs/fitting.md "Speed"). Keep up to 64 MB.
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
#endif
  CLI::App app{"panopose: track people and fit 3D skeletons from a pair of 360 cameras.\n"
               "Without a subcommand it opens the GUI (on the built-in demo scene when no\n"
               "project is given)."};
  app.set_version_flag("--version", std::string("panopose ") + PANOPOSE_VERSION);
  app.require_subcommand(0, 1);

  std::string project, screenshot, view = "main";
  int frame = 0;
  app.add_option("project", project, "Project file to open in the GUI");
  app.add_option("--screenshot", screenshot, "Render one frame to this PNG and exit");
  app.add_option("--frame", frame, "Frame to show first")->check(CLI::NonNegativeNumber);
  app.add_option("--view", view, "View for --screenshot")->check(CLI::IsMember({"main", "player", "project", "3d"}));

  panopose::cli::Registry reg;
  panopose::cli::RegisterInfo(app, reg);
  panopose::cli::RegisterDetect(app, reg);
  panopose::cli::RegisterFit(app, reg);
  panopose::cli::RegisterTrack(app, reg);  // track, bench track
  panopose::cli::RegisterRun(app, reg);    // run (detect + track + fit)
  panopose::cli::RegisterEval(app, reg);   // eval (tracking)
  panopose::cli::RegisterSync(app, reg);   // sync (motion-energy estimate)
  panopose::cli::RegisterSynth(app, reg);
  panopose::cli::RegisterBenchSynth(app, reg);
  panopose::cli::RegisterBenchVideo(app, reg);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (auto& [sub, action] : reg.commands)
      if (sub->parsed()) return action();
    // A word that is neither a subcommand nor an existing file is a typo, not a
    // project to open: say so instead of opening a GUI that shows an error.
    if (!project.empty() && !std::filesystem::exists(project)) {
      std::cerr << "panopose: '" << project
                << "' is neither a subcommand nor an existing project file.\n"
                << "Run 'panopose --help' for the subcommands.\n";
      return 2;
    }
#ifdef PANOPOSE_WITH_GUI
    panopose::ui::GuiOptions opt;
    opt.project = project;
    opt.screenshot = screenshot;
    opt.frame = frame;
    opt.view = view;
    return panopose::ui::RunGui(opt);
#else
    std::cerr << "panopose: this build has no GUI (configured with PANOPOSE_BUILD_GUI=OFF).\n"
              << "Run 'panopose --help' for the command-line tools.\n";
    return 2;
#endif
  } catch (const panopose::Error& e) {
    std::cerr << "panopose: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "panopose: internal error: " << e.what() << "\n";
    return 3;
  }
}
