#include "engine/session/edit.h"

#include <climits>

namespace panopose {
namespace {

struct KindName {
  EditKind kind;
  const char* name;
};
constexpr KindName kKindNames[] = {
    {EditKind::kSeed, "seed"},   {EditKind::kReassign, "reassign"}, {EditKind::kSwap, "swap"},
    {EditKind::kSplit, "split"}, {EditKind::kMerge, "merge"},       {EditKind::kOccluded, "occluded"},
    {EditKind::kJointFix, "joint_fix"}, {EditKind::kPoseAttach, "pose_attach"}};

}  // namespace

const char* ToString(EditKind kind) {
  for (const auto& k : kKindNames)
    if (k.kind == kind) return k.name;
  return "?";
}

bool Edit::operator==(const Edit& o) const {
  return kind == o.kind && frame == o.frame && frame_end == o.frame_end && camera == o.camera &&
         segment == o.segment && person == o.person && other_person == o.other_person &&
         joint == o.joint && position == o.position && missing == o.missing;
}

Json EditToJson(const Edit& e) {
  Json j;
  j["kind"] = ToString(e.kind);
  j["frame"] = e.frame;
  if (e.frame_end >= 0) j["frame_end"] = e.frame_end;
  if (!e.camera.empty()) j["camera"] = e.camera;
  if (e.segment >= 0) j["segment"] = e.segment;
  if (e.person >= 0) j["person"] = e.person;
  if (e.other_person >= 0) j["other_person"] = e.other_person;
  if (e.kind == EditKind::kJointFix) {
    j["joint"] = e.joint;
    if (e.missing) j["missing"] = true;
    else j["position"] = {e.position.x(), e.position.y()};
  }
  if (e.kind == EditKind::kPoseAttach) j["position"] = {e.position.x(), e.position.y()};
  return j;
}

Edit EditFromJson(const JsonCursor& c) {
  c.CheckKnownKeys({"kind", "frame", "frame_end", "camera", "segment", "person", "other_person",
                    "joint", "position", "missing"});
  Edit e;
  const std::string kind = c["kind"].AsString();
  bool found = false;
  for (const auto& k : kKindNames)
    if (kind == k.name) {
      e.kind = k.kind;
      found = true;
    }
  if (!found)
    c["kind"].Fail("unknown edit kind \"" + kind +
                   "\" (expected seed, reassign, swap, split, merge, occluded, joint_fix or pose_attach)");
  e.frame = c["frame"].AsInt();
  if (e.frame < 0) c["frame"].Fail("frame must not be negative");
  e.frame_end = c.GetInt("frame_end", -1);
  e.camera = c.GetString("camera", "");
  e.segment = c.GetInt("segment", -1);
  e.person = c.GetInt("person", -1);
  e.other_person = c.GetInt("other_person", -1);

  auto need = [&](const char* key) { (void)c[key]; };  // throws "missing required member"
  need("person");
  if (e.person < 0) c["person"].Fail("person id must not be negative");
  switch (e.kind) {
    case EditKind::kSeed:
    case EditKind::kReassign:
      need("camera");
      need("segment");
      if (e.segment < 0) c["segment"].Fail("segment index must not be negative");
      break;
    case EditKind::kSwap:
    case EditKind::kSplit:
    case EditKind::kMerge:
      need("other_person");
      if (e.other_person < 0 || e.other_person == e.person)
        c["other_person"].Fail("must be a different, non-negative person id");
      break;
    case EditKind::kOccluded:
      need("frame_end");
      if (e.frame_end < e.frame) c["frame_end"].Fail("frame_end must not be before frame");
      break;
    case EditKind::kJointFix: {
      need("camera");
      e.joint = c["joint"].AsInt();
      if (e.joint < 0 || e.joint >= 18) c["joint"].Fail("joint must be in 0..17 (COCO-18 order)");
      e.missing = c.GetBool("missing", false);
      if (!e.missing) {  // a moved joint needs its position; a deleted one has none
        const auto p = c["position"].AsFixed<2>();
        e.position = Eigen::Vector2d(p[0], p[1]);
      }
      break;
    }
    case EditKind::kPoseAttach: {
      need("camera");
      const auto p = c["position"].AsFixed<2>();
      e.position = Eigen::Vector2d(p[0], p[1]);
      break;
    }
  }
  return e;
}

int EarliestAffectedFrame(const std::vector<Edit>& edits) {
  int f = INT_MAX;
  for (const Edit& e : edits) f = std::min(f, e.frame);
  return f;
}

}  // namespace panopose
