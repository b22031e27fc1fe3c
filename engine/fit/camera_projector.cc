#include "engine/fit/camera_projector.h"

namespace panopose {

CameraProjector CameraProjector::FromRigCamera(const RigCamera& cam) {
  CameraProjector p;
  p.kind = cam.model->kind();
  p.model_from_world = cam.world_from_model.transpose();
  p.position = cam.position;
  p.width = cam.model->width();
  p.height = cam.model->height();
  if (p.kind == CameraModelKind::kPinhole)
    p.intrinsics = static_cast<const PinholeCamera&>(*cam.model).intrinsics();
  return p;
}

bool CameraProjector::ProjectPoint(const Eigen::Vector3d& p_world, Eigen::Vector2d* px) const {
  const Eigen::Vector3d p = model_from_world * (p_world - position);
  if (!p.allFinite()) return false;
  if (kind == CameraModelKind::kPinhole && p.z() < kMinDepth) return false;
  if (kind == CameraModelKind::kEquirect && p.norm() < 1e-9) return false;
  Project(p_world.data(), px->data());
  return px->allFinite();
}

Eigen::Vector2d CameraProjector::Difference(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  Eigen::Vector2d r;
  Residual(a.data(), b.data(), r.data());
  return r;
}

double CameraProjector::PixelsPerRadian() const {
  return kind == CameraModelKind::kEquirect ? width / kTwoPi : intrinsics.fx;
}

std::vector<CameraProjector> MakeProjectors(const Rig& rig) {
  std::vector<CameraProjector> out;
  for (const RigCamera& c : rig.cameras) out.push_back(CameraProjector::FromRigCamera(c));
  return out;
}

}  // namespace panopose
