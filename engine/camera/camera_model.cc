#include "engine/camera/camera_model.h"

#include "engine/camera/equirect_camera.h"
#include "engine/camera/pinhole_camera.h"
#include "engine/core/error.h"

namespace panopose {

std::string ToString(CameraModelKind kind) {
  switch (kind) {
    case CameraModelKind::kEquirect: return "equirect";
    case CameraModelKind::kPinhole: return "pinhole";
  }
  return "unknown";
}

std::unique_ptr<CameraModel> CameraModelFromJson(const JsonCursor& cam) {
  const std::string model = cam["model"].AsString();
  const int w = cam["width"].AsInt();
  const int h = cam["height"].AsInt();
  if (w <= 0) cam["width"].Fail("must be a positive number of pixels");
  if (h <= 0) cam["height"].Fail("must be a positive number of pixels");
  if (model == "equirect") return std::make_unique<EquirectCamera>(w, h);
  if (model == "pinhole") {
    const JsonCursor k = cam["K"];
    k.CheckKnownKeys({"fx", "fy", "cx", "cy"});
    PinholeIntrinsics in;
    in.fx = k["fx"].AsDouble();
    in.fy = k["fy"].AsDouble();
    in.cx = k["cx"].AsDouble();
    in.cy = k["cy"].AsDouble();
    if (!(in.fx > 0)) k["fx"].Fail("focal length must be positive");
    if (!(in.fy > 0)) k["fy"].Fail("focal length must be positive");
    if (cam.Has("distortion")) {
      const std::vector<double> d = cam["distortion"].AsDoubles();
      if (d.size() != 4 && d.size() != 5)
        cam["distortion"].Fail("expected 4 or 5 coefficients (k1, k2, p1, p2[, k3]), got " +
                               std::to_string(d.size()));
      for (size_t i = 0; i < d.size(); ++i) in.dist[i] = d[i];
    }
    return std::make_unique<PinholeCamera>(w, h, in);
  }
  cam["model"].Fail("unknown camera model \"" + model + "\" (expected \"equirect\" or \"pinhole\")");
}

}  // namespace panopose
