#include "ui/gui_main.h"

#include <opencv2/imgcodecs.hpp>

#include "engine/core/error.h"
#include "ui/gui_app.h"

namespace panopose::ui {

int RunGui(const GuiOptions& options) {
  if (options.screenshot.empty()) {
    GuiApp app(options);
    return app.Run();
  }
  GuiOptions o = options;
  o.deterministic = true;
  cv::Mat image;
  {
    GuiApp app(o);
    image = app.Capture(4);
  }
  const std::filesystem::path& out = options.screenshot;
  std::error_code ec;
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path(), ec);
  if (!cv::imwrite(out.string(), image))
    throw Error("cannot write the screenshot " + out.string() +
                " (is the folder writable, and the extension .png?)");
  return 0;
}

}  // namespace panopose::ui
