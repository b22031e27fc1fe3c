#include "engine/export/skeleton_export.h"

#include <cstdio>
#include <iomanip>
#include <sstream>

#include <Eigen/Geometry>

#include "engine/core/atomic_file.h"
#include "engine/core/json_file.h"
#include "engine/skeleton/bone_lengths.h"

namespace panopose {
namespace {

Eigen::Matrix3d AxisChange(bool y_up) {
  Eigen::Matrix3d c = Eigen::Matrix3d::Identity();
  if (y_up) c << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  return c;
}

int NumChildBones(int joint) {
  int n = 0;
  for (const Bone& b : kBones) n += b.parent == joint;
  return n;
}

// One BVH joint: either a skeleton joint or a hub carrying one bone's rotation.
struct BvhNode {
  std::string name;
  int parent = -1;                // node index
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // world-axes rest offset, metres
  int joint = -1;                 // skeleton joint it carries (-1 for hubs)
  int bone = -1;                  // bone whose rotation it carries (-1: none / root)
  std::vector<int> children;
};

std::vector<BvhNode> BuildHierarchy(const std::array<double, kNumBones>& lengths) {
  std::vector<BvhNode> nodes;
  std::array<int, kNumJoints> node_of{};
  node_of.fill(-1);
  nodes.push_back({"Neck", -1, Eigen::Vector3d::Zero(), kNeck, -1, {}});
  node_of[kNeck] = 0;
  for (int b = 0; b < kNumBones; ++b) {  // kBones is parent-first
    const int p = kBones[b].parent, c = kBones[b].child;
    int parent_node = node_of[p];
    if (NumChildBones(p) > 1) {
      BvhNode hub{std::string(JointName(p)) + "_to_" + JointName(c), parent_node,
                  Eigen::Vector3d::Zero(), -1, b, {}};
      nodes.push_back(hub);
      parent_node = static_cast<int>(nodes.size()) - 1;
      nodes[hub.parent].children.push_back(parent_node);
    } else {
      nodes[parent_node].bone = b;  // the single child bone's rotation lives on P
    }
    nodes.push_back({JointName(c), parent_node, lengths[b] * RestDirection(b), c, -1, {}});
    node_of[c] = static_cast<int>(nodes.size()) - 1;
    nodes[parent_node].children.push_back(node_of[c]);
  }
  return nodes;
}

Eigen::Matrix3d BodyFrame(const Pose3D& p) {
  Eigen::Vector3d left = (p.joints[kLShoulder] - p.joints[kRShoulder]) + (p.joints[kLHip] - p.joints[kRHip]);
  left.z() = 0;
  if (left.norm() < 1e-9) left = Eigen::Vector3d::UnitY();
  left.normalize();
  Eigen::Matrix3d m;
  m.col(0) = left.cross(Eigen::Vector3d::UnitZ()).normalized();
  m.col(1) = left;
  m.col(2) = Eigen::Vector3d::UnitZ();
  return m;
}

// Global (world-axes) rotation of every node for one pose.
std::vector<Eigen::Matrix3d> NodeRotations(const std::vector<BvhNode>& nodes, const Pose3D& pose) {
  std::vector<Eigen::Matrix3d> q(nodes.size(), Eigen::Matrix3d::Identity());
  q[0] = BodyFrame(pose);
  for (size_t i = 0; i < nodes.size(); ++i) {
    const BvhNode& n = nodes[i];
    const Eigen::Matrix3d parent = n.parent >= 0 ? q[n.parent] : Eigen::Matrix3d::Identity();
    if (i == 0) continue;
    if (n.bone < 0) {
      q[i] = parent;
      continue;
    }
    const int b = n.bone;
    const Eigen::Vector3d u = pose.joints[kBones[b].child] - pose.joints[kBones[b].parent];
    const Eigen::Vector3d from = parent * RestDirection(b);
    const Eigen::Matrix3d r = u.norm() > 1e-12
                                  ? Eigen::Quaterniond::FromTwoVectors(from, u.normalized()).toRotationMatrix()
                                  : Eigen::Matrix3d::Identity();
    q[i] = r * parent;
  }
  // The root carries no bone, but its children that are single-bone joints were
  // handled above; the neck's own rotation is the body frame.
  return q;
}

std::vector<Pose3D> FilledPoses(const PersonFit& fit) {
  std::vector<Pose3D> poses = FittedPoses(fit);
  int first = -1;
  for (size_t f = 0; f < poses.size() && first < 0; ++f)
    if (fit.frames[f].status != FitStatus::kMissing) first = static_cast<int>(f);
  if (first < 0) {  // never fitted: a neutral skeleton at the origin
    std::array<Eigen::Vector3d, kNumBones> dirs;
    for (int b = 0; b < kNumBones; ++b) dirs[b] = NeutralDirection(b);
    Pose3D p;
    p.joints[kNeck] = Eigen::Vector3d::Zero();
    for (int b = 0; b < kNumBones; ++b)
      p.joints[kBones[b].child] = p.joints[kBones[b].parent] + fit.bones.Length(b) * dirs[b];
    for (auto& q : poses) q = p;
    return poses;
  }
  for (int f = 0; f < first; ++f) poses[f] = poses[first];
  return poses;
}

std::string Num(double v, int precision = 6) {
  if (!std::isfinite(v)) v = 0;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  return buf;
}

void WriteNode(const std::vector<BvhNode>& nodes, int i, const Eigen::Matrix3d& c, double k, int depth,
               std::ostringstream& os) {
  const std::string ind(2 * depth, ' ');
  const BvhNode& n = nodes[i];
  const Eigen::Vector3d off = c * n.offset * k;
  os << ind << (i == 0 ? "ROOT " : "JOINT ") << n.name << "\n" << ind << "{\n";
  os << ind << "  OFFSET " << Num(off.x()) << " " << Num(off.y()) << " " << Num(off.z()) << "\n";
  if (i == 0) os << ind << "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
  else os << ind << "  CHANNELS 3 Zrotation Xrotation Yrotation\n";
  for (int ch : n.children) WriteNode(nodes, ch, c, k, depth + 1, os);
  if (n.children.empty()) {
    const Eigen::Vector3d stub = n.joint >= 0 ? Eigen::Vector3d(0.05 * RestDirection(BoneOfJoint(n.joint)))
                                             : Eigen::Vector3d::Zero();
    const Eigen::Vector3d end = c * stub * k;
    os << ind << "  End Site\n" << ind << "  {\n"
       << ind << "    OFFSET " << Num(end.x()) << " " << Num(end.y()) << " " << Num(end.z()) << "\n"
       << ind << "  }\n";
  }
  os << ind << "}\n";
}

std::vector<int> DepthFirst(const std::vector<BvhNode>& nodes) {
  std::vector<int> order, stack = {0};
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    order.push_back(i);
    for (auto it = nodes[i].children.rbegin(); it != nodes[i].children.rend(); ++it) stack.push_back(*it);
  }
  return order;
}

Json Vec(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

}  // namespace

std::string BvhText(const PersonFit& fit, const ExportOptions& options) {
  const auto nodes = BuildHierarchy(fit.bones.Lengths());
  const Eigen::Matrix3d c = AxisChange(options.y_up);
  const double k = options.bvh_units_per_metre;
  std::ostringstream os;
  os << "HIERARCHY\n";
  WriteNode(nodes, 0, c, k, 0, os);
  const std::vector<Pose3D> poses = FilledPoses(fit);
  os << "MOTION\nFrames: " << poses.size() << "\nFrame Time: " << Num(1.0 / options.fps, 8) << "\n";
  const std::vector<int> order = DepthFirst(nodes);  // the file's channel order
  for (const Pose3D& pose : poses) {
    const auto q = NodeRotations(nodes, pose);
    const Eigen::Vector3d root = c * pose.joints[kNeck] * k;
    os << Num(root.x()) << " " << Num(root.y()) << " " << Num(root.z());
    for (int i : order) {
      const Eigen::Matrix3d parent = nodes[i].parent >= 0 ? q[nodes[i].parent] : Eigen::Matrix3d::Identity();
      const Eigen::Matrix3d local = c * (parent.transpose() * q[i]) * c.transpose();
      const Eigen::Vector3d zxy = local.eulerAngles(2, 0, 1) * (180.0 / kPi);
      os << " " << Num(zxy[0]) << " " << Num(zxy[1]) << " " << Num(zxy[2]);
    }
    os << "\n";
  }
  return os.str();
}

std::string JointsCsvText(const PersonFit& fit, const ExportOptions& options) {
  std::ostringstream os;
  os << "frame,time_s,status";
  for (int j = 0; j < kNumJoints; ++j) os << "," << JointName(j) << "_x," << JointName(j) << "_y," << JointName(j) << "_z";
  os << "\n";
  for (size_t f = 0; f < fit.frames.size(); ++f) {
    const FitFrame& ff = fit.frames[f];
    os << f << "," << Num(f / options.fps, 6) << "," << ToString(ff.status);
    for (int j = 0; j < kNumJoints; ++j) {
      if (!ff.pose.valid[j]) {
        os << ",,,";
        continue;
      }
      const Eigen::Vector3d& p = ff.pose.joints[j];
      os << "," << Num(p.x()) << "," << Num(p.y()) << "," << Num(p.z());
    }
    os << "\n";
  }
  return os.str();
}

std::string JointsJsonText(const PersonFit& fit, const ExportOptions& options) {
  Json j;
  j["schema"] = "panopose.person_joints";
  j["version"] = 1;
  j["person"] = fit.person_id;
  j["fps"] = options.fps;
  j["units"] = "m";
  j["axes"] = "world, +Z up";
  Json names = Json::array();
  for (int k = 0; k < kNumJoints; ++k) names.push_back(JointName(k));
  j["joint_names"] = names;
  Json bones = Json::array();
  for (int b = 0; b < kNumBones; ++b)
    bones.push_back({{"parent", JointName(kBones[b].parent)}, {"child", JointName(kBones[b].child)},
                     {"length_m", fit.bones.Length(b)}});
  j["bones"] = bones;
  Json frames = Json::array();
  for (size_t f = 0; f < fit.frames.size(); ++f) {
    const FitFrame& ff = fit.frames[f];
    Json fr = {{"frame", f}, {"status", ToString(ff.status)}};
    Json joints = Json::array();
    for (int k = 0; k < kNumJoints; ++k) joints.push_back(ff.pose.valid[k] ? Vec(ff.pose.joints[k]) : Json());
    fr["joints"] = joints;
    frames.push_back(fr);
  }
  j["frames"] = frames;
  return j.dump(1) + "\n";
}

std::string TrcText(const PersonFit& fit, const std::string& file_name, const ExportOptions& options) {
  const Eigen::Matrix3d c = AxisChange(options.y_up);
  const size_t n = fit.frames.size();
  std::ostringstream os;
  os << "PathFileType\t4\t(X/Y/Z)\t" << file_name << "\n";
  os << "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n";
  os << Num(options.fps, 2) << "\t" << Num(options.fps, 2) << "\t" << n << "\t" << kNumJoints << "\tm\t"
     << Num(options.fps, 2) << "\t1\t" << n << "\n";
  os << "Frame#\tTime";
  for (int j = 0; j < kNumJoints; ++j) os << "\t" << JointName(j) << "\t\t";
  os << "\n\t";
  for (int j = 0; j < kNumJoints; ++j) os << "\tX" << j + 1 << "\tY" << j + 1 << "\tZ" << j + 1;
  os << "\n\n";
  for (size_t f = 0; f < n; ++f) {
    const FitFrame& ff = fit.frames[f];
    os << f + 1 << "\t" << Num(f / options.fps, 6);
    for (int j = 0; j < kNumJoints; ++j) {
      if (!ff.pose.valid[j]) {
        os << "\t\t\t";
        continue;
      }
      const Eigen::Vector3d p = c * ff.pose.joints[j];
      os << "\t" << Num(p.x()) << "\t" << Num(p.y()) << "\t" << Num(p.z());
    }
    os << "\n";
  }
  return os.str();
}

std::vector<std::filesystem::path> ExportPerson(const PersonFit& fit, const std::filesystem::path& dir,
                                                const ExportOptions& options) {
  std::filesystem::create_directories(dir);
  const std::string stem = "person_" + std::to_string(fit.person_id);
  std::vector<std::filesystem::path> files = {dir / (stem + ".bvh"), dir / (stem + ".csv"),
                                              dir / (stem + ".json"), dir / (stem + ".trc")};
  AtomicWriteOptions wo;
  wo.keep_backup = false;
  WriteFileAtomic(files[0], BvhText(fit, options), wo);
  WriteFileAtomic(files[1], JointsCsvText(fit, options), wo);
  WriteFileAtomic(files[2], JointsJsonText(fit, options), wo);
  WriteFileAtomic(files[3], TrcText(fit, stem + ".trc", options), wo);
  return files;
}

}  // namespace panopose
