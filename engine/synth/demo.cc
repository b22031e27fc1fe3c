#include "engine/synth/demo.h"

#include <chrono>
#include <system_error>
#include <unistd.h>

#include "engine/core/error.h"
#include "engine/core/paths.h"
#include "engine/synth/presets.h"

namespace panopose::synth {
namespace fs = std::filesystem;

fs::path EnsureDemoProject(const ProgressCallback& progress) {
  const fs::path dir = CacheDir() / (std::string("demo-") + PANOPOSE_VERSION);
  const fs::path project = dir / "scene.panopose.json";
  if (fs::exists(project)) return project;
  const fs::path tmp =
      CacheDir() / (".demo-tmp-" + std::to_string(::getpid()) + "-" +
                    std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
  std::error_code ec;
  fs::remove_all(tmp, ec);
  try {
    Json j = PresetJson(kDemoPreset);
    SpecOverrides o;
    o.width = kDemoWidth;
    o.frames = kDemoFrames;
    ApplyOverrides(o, &j);
    const SceneSpec spec = SceneSpecFromJson(JsonCursor(j, std::string("preset ") + kDemoPreset), {});
    SynthOptions opt;
    opt.progress = progress;
    GenerateScene(spec, j, tmp, opt);
    fs::rename(tmp, dir, ec);
    if (ec) {
      // Another process may have won the race; use its result.
      fs::remove_all(tmp, ec);
      if (!fs::exists(project)) throw Error(dir.string() + ": cannot create the demo project");
    }
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  return project;
}

}  // namespace panopose::synth
