#include "engine/camera/rig.h"

#include <cmath>
#include <set>

#include <Eigen/Geometry>

#include "engine/camera/equirect_camera.h"
#include "engine/core/angles.h"
#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace panopose {
namespace {

// Rotation from the body frame (forward, left, up) into the pinhole model frame
// (right, down, forward).
Eigen::Matrix3d PinholeFromBody() {
  Eigen::Matrix3d m;
  m << 0, -1, 0,  //
      0, 0, -1,   //
      1, 0, 0;
  return m;
}

Eigen::Vector3d ReadVec3(const JsonCursor& c) {
  const auto a = c.AsFixed<3>();
  return Eigen::Vector3d(a[0], a[1], a[2]);
}

Eigen::Matrix3d ReadMat3(const JsonCursor& c) {
  if (c.Size() != 3) c.Fail("expected a 3x3 matrix (3 rows of 3 numbers)");
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) {
    const auto row = c.At(r).AsFixed<3>();
    for (int k = 0; k < 3; ++k) m(r, k) = row[k];
  }
  return m;
}

bool IsRotation(const Eigen::Matrix3d& r) {
  return (r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
         std::fabs(r.determinant() - 1.0) < 1e-6;
}

}  // namespace

std::string ToString(CameraRole role) {
  return role == CameraRole::kInput ? "input" : "evaluation";
}

Eigen::Matrix3d WorldFromModelYawPitchRoll(CameraModelKind kind, double yaw, double pitch,
                                           double roll) {
  // Pitch up = rotation about +Y (left) by -pitch (a positive rotation about +Y
  // turns forward towards -Z).
  const Eigen::Matrix3d world_from_body =
      (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  if (kind == CameraModelKind::kPinhole) return world_from_body * PinholeFromBody().transpose();
  return world_from_body;
}

std::optional<Ray> RigCamera::PixelRay(const Eigen::Vector2d& px) const {
  const auto b = model->PixelToBearing(px);
  if (!b) return std::nullopt;
  Ray r;
  r.origin = position;
  r.direction = (world_from_model * *b).normalized();
  return r;
}

Eigen::Vector3d RigCamera::AzimuthToWorldDirection(double theta) const {
  return world_from_model * AzimuthElevationToBearing(theta, 0.0);
}

int Rig::Find(const std::string& name) const {
  for (size_t i = 0; i < cameras.size(); ++i)
    if (cameras[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<int> Rig::InputCameras() const {
  std::vector<int> out;
  for (size_t i = 0; i < cameras.size(); ++i)
    if (cameras[i].role == CameraRole::kInput) out.push_back(static_cast<int>(i));
  return out;
}

std::vector<int> Rig::EvaluationCameras() const {
  std::vector<int> out;
  for (size_t i = 0; i < cameras.size(); ++i)
    if (cameras[i].role == CameraRole::kEvaluation) out.push_back(static_cast<int>(i));
  return out;
}

double Rig::Baseline(int a, int b) const {
  return (cameras.at(a).position - cameras.at(b).position).norm();
}

void Rig::Validate(const std::string& source) const {
  std::set<std::string> names;
  for (size_t i = 0; i < cameras.size(); ++i) {
    const RigCamera& c = cameras[i];
    const std::string where = source + ": /cameras/" + std::to_string(i);
    if (c.name.empty()) throw Error(where + "/name: camera name must not be empty");
    if (!names.insert(c.name).second)
      throw Error(where + "/name: duplicate camera name \"" + c.name + "\"");
    if (!c.model) throw Error(where + ": camera has no model");
    if (!c.position.allFinite()) throw Error(where + "/position: not finite");
    if (!IsRotation(c.world_from_model))
      throw Error(where + ": rotation is not orthonormal with determinant 1");
  }
  const size_t inputs = InputCameras().size();
  if (inputs < 2)
    throw Error(source + ": /cameras: a rig needs at least two cameras with role \"input\", found " +
                std::to_string(inputs));
  const auto in = InputCameras();
  for (size_t a = 0; a < in.size(); ++a)
    for (size_t b = a + 1; b < in.size(); ++b)
      if (Baseline(in[a], in[b]) < 1e-3)
        throw Error(source + ": /cameras: input cameras \"" + cameras[in[a]].name + "\" and \"" +
                    cameras[in[b]].name + "\" share a position (zero baseline)");
}

Rig RigFromJson(const JsonCursor& node) {
  node.RequireObject();
  node.CheckKnownKeys({"schema", "version", "world", "cameras"});
  if (node.Has("version") && node["version"].AsInt() > 1)
    node["version"].Fail("rig format version " + std::to_string(node["version"].AsInt()) +
                         " is newer than this build supports (1)");
  Rig rig;
  const JsonCursor cams = node["cameras"];
  for (size_t i = 0; i < cams.Size(); ++i) {
    const JsonCursor c = cams.At(i);
    c.CheckKnownKeys({"name", "role", "model", "width", "height", "K", "distortion", "position",
                      "yaw_pitch_roll_deg", "cam_from_world"});
    RigCamera cam;
    cam.name = c["name"].AsString();
    const std::string role = c.GetString("role", "input");
    if (role == "input") cam.role = CameraRole::kInput;
    else if (role == "evaluation") cam.role = CameraRole::kEvaluation;
    else c["role"].Fail("unknown role \"" + role + "\" (expected \"input\" or \"evaluation\")");
    cam.model = CameraModelFromJson(c);
    if (c.Has("cam_from_world")) {
      if (c.Has("position") || c.Has("yaw_pitch_roll_deg"))
        c.Fail("give either \"cam_from_world\" or \"position\" + \"yaw_pitch_roll_deg\", not both");
      const JsonCursor p = c["cam_from_world"];
      p.CheckKnownKeys({"R", "t"});
      const Eigen::Matrix3d r = ReadMat3(p["R"]);
      if (!IsRotation(r)) p["R"].Fail("not a rotation matrix (orthonormal, determinant 1)");
      const Eigen::Vector3d t = ReadVec3(p["t"]);
      cam.world_from_model = r.transpose();
      cam.position = -r.transpose() * t;
    } else {
      cam.position = ReadVec3(c["position"]);
      const Eigen::Vector3d ypr =
          c.Has("yaw_pitch_roll_deg") ? ReadVec3(c["yaw_pitch_roll_deg"]) : Eigen::Vector3d::Zero();
      cam.yaw_pitch_roll_deg = ypr;
      cam.world_from_model = WorldFromModelYawPitchRoll(cam.model->kind(), DegToRad(ypr[0]),
                                                        DegToRad(ypr[1]), DegToRad(ypr[2]));
    }
    rig.cameras.push_back(std::move(cam));
  }
  rig.Validate(node.source());
  return rig;
}

Json RigToJson(const Rig& rig) {
  Json out;
  out["schema"] = "panopose.rig";
  out["version"] = 1;
  out["world"] = "right-handed, metres, +Z up, floor z = 0";
  out["cameras"] = Json::array();
  for (const RigCamera& c : rig.cameras) {
    Json j;
    j["name"] = c.name;
    j["role"] = ToString(c.role);
    c.model->ToJson(&j);
    if (c.yaw_pitch_roll_deg) {
      j["position"] = {c.position.x(), c.position.y(), c.position.z()};
      const Eigen::Vector3d& y = *c.yaw_pitch_roll_deg;
      j["yaw_pitch_roll_deg"] = {y.x(), y.y(), y.z()};
    } else {
      const Eigen::Matrix3d r = c.world_from_model.transpose();
      const Eigen::Vector3d t = -r * c.position;
      Json rows = Json::array();
      for (int k = 0; k < 3; ++k) rows.push_back({r(k, 0), r(k, 1), r(k, 2)});
      j["cam_from_world"] = {{"R", rows}, {"t", {t.x(), t.y(), t.z()}}};
    }
    out["cameras"].push_back(j);
  }
  return out;
}

Rig LoadRig(const std::filesystem::path& file) {
  const Json j = ReadJsonFile(file);
  return RigFromJson(JsonCursor(j, file.string()));
}

void SaveRig(const Rig& rig, const std::filesystem::path& file) {
  WriteFileAtomic(file, RigToJson(rig).dump(2) + "\n");
}

Rig MakeStereo360Rig(const Stereo360RigOptions& o) {
  Rig rig;
  auto model = std::make_shared<EquirectCamera>(o.width, o.height);
  const char* names[2] = {"cam_a", "cam_b"};
  for (int i = 0; i < 2; ++i) {
    RigCamera c;
    c.name = names[i];
    c.model = model;
    c.position = Eigen::Vector3d((i == 0 ? -0.5 : 0.5) * o.baseline_m, 0.0, o.height_m);
    c.yaw_pitch_roll_deg = Eigen::Vector3d(90.0, 0.0, 0.0);
    c.world_from_model =
        WorldFromModelYawPitchRoll(CameraModelKind::kEquirect, DegToRad(90.0), 0.0, 0.0);
    rig.cameras.push_back(c);
  }
  if (o.evaluation_position) {
    RigCamera c;
    c.name = "cam_eval";
    c.role = CameraRole::kEvaluation;
    c.model = model;
    c.position = *o.evaluation_position;
    c.yaw_pitch_roll_deg = Eigen::Vector3d(o.evaluation_yaw_deg, 0.0, 0.0);
    c.world_from_model = WorldFromModelYawPitchRoll(CameraModelKind::kEquirect,
                                                    DegToRad(o.evaluation_yaw_deg), 0.0, 0.0);
    rig.cameras.push_back(c);
  }
  rig.Validate("stereo rig");
  return rig;
}

}  // namespace panopose
