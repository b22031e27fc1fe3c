#include "engine/io/import_openpose.h"

#include <algorithm>
#include <cctype>

#include "engine/core/error.h"
#include "engine/io/import_keypoints.h"

namespace panopose {
namespace {

namespace fs = std::filesystem;

// COCO-18 joint j is BODY_25 keypoint j for j < 8 and j + 1 after (BODY_25 inserts
// MidHip at 8).
int Body25Index(int j) { return j < 8 ? j : j + 1; }

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

double Dist(const std::vector<double>& v, int a, int b) {
  return std::hypot(v[3 * a] - v[3 * b], v[3 * a + 1] - v[3 * b + 1]);
}
bool Has(const std::vector<double>& v, int k) { return v[3 * k + 2] > 0.0; }

// Distance of keypoint a from the midpoint of b and c, over |b - c|; < 0 when one
// of them is missing.
double MidpointResidual(const std::vector<double>& v, int a, int b, int c) {
  if (!Has(v, a) || !Has(v, b) || !Has(v, c)) return -1.0;
  const double span = Dist(v, b, c);
  if (span <= 1e-6) return -1.0;
  const double mx = 0.5 * (v[3 * b] + v[3 * c]), my = 0.5 * (v[3 * b + 1] + v[3 * c + 1]);
  return std::hypot(v[3 * a] - mx, v[3 * a + 1] - my) / span;
}

// > 0: looks like BODY_25, < 0: like BODY_25B. BODY_25's neck (1) lies between the
// shoulders (2, 5) and its mid-hip (8) between the hips (9, 12); in BODY_25B those
// indices are eyes, a shoulder, an elbow, a wrist and a hip, which never line up so.
int Body25Vote(const std::vector<double>& v) {
  int vote = 0;
  for (const auto& [a, b, c] : {std::array<int, 3>{1, 2, 5}, std::array<int, 3>{8, 9, 12}}) {
    const double r = MidpointResidual(v, a, b, c);
    if (r >= 0) vote += r < 0.25 ? 1 : -1;
  }
  return vote;
}

}  // namespace

int OpenPoseBody25Votes(const JsonCursor& people) {
  int votes = 0;
  for (size_t i = 0; i < people.Size(); ++i) {
    const JsonCursor p = people.At(i);
    if (!p.Has("pose_keypoints_2d")) continue;
    const std::vector<double> v = p["pose_keypoints_2d"].AsDoubles();
    if (v.size() == 3 * 25) votes += Body25Vote(v);
  }
  return votes;
}

namespace {

OpenPoseBodyModel Detect(const JsonCursor& people, int extra_votes) {
  size_t n = 0;
  for (size_t i = 0; i < people.Size(); ++i) {
    const JsonCursor p = people.At(i);
    if (!p.Has("pose_keypoints_2d")) continue;
    const size_t size = p["pose_keypoints_2d"].Size();
    if (size == 3 * 18) return OpenPoseBodyModel::kCoco18;
    n = std::max(n, size);
  }
  if (n == 3 * 25)
    return OpenPoseBody25Votes(people) + extra_votes < 0 ? OpenPoseBodyModel::kBody25B
                                                         : OpenPoseBodyModel::kBody25;
  return OpenPoseBodyModel::kAuto;
}

int ExpectedCount(OpenPoseBodyModel m) { return m == OpenPoseBodyModel::kCoco18 ? 18 : 25; }

}  // namespace

const char* ToString(OpenPoseBodyModel m) {
  switch (m) {
    case OpenPoseBodyModel::kAuto: return "auto";
    case OpenPoseBodyModel::kBody25: return "body_25";
    case OpenPoseBodyModel::kBody25B: return "body_25b";
    case OpenPoseBodyModel::kCoco18: return "coco_18";
  }
  return "?";
}

OpenPoseBodyModel OpenPoseBodyModelFromString(const std::string& s) {
  const std::string l = Lower(s);
  for (auto m : {OpenPoseBodyModel::kAuto, OpenPoseBodyModel::kBody25, OpenPoseBodyModel::kBody25B,
                 OpenPoseBodyModel::kCoco18})
    if (l == ToString(m)) return m;
  if (l == "coco" || l == "coco18") return OpenPoseBodyModel::kCoco18;
  throw Error("unknown OpenPose body model \"" + s +
              "\" (expected auto, body_25, body_25b or coco_18)");
}

Pose2D OpenPoseToCoco18(const std::vector<double>& v, OpenPoseBodyModel model) {
  // Raw values only; filtering happens in OpenPoseFromJson.
  Pose2D p;
  auto take = [&](int j, int k) {
    p.joints[j].px = {v[3 * k], v[3 * k + 1]};
    p.joints[j].confidence = v[3 * k + 2];
  };
  for (int j = 0; j < kNumJoints; ++j) {
    switch (model) {
      case OpenPoseBodyModel::kCoco18: take(j, j); break;
      case OpenPoseBodyModel::kBody25: take(j, Body25Index(j)); break;
      case OpenPoseBodyModel::kBody25B:
        if (kCoco18FromCoco17[j] >= 0) take(j, kCoco18FromCoco17[j]);
        break;
      case OpenPoseBodyModel::kAuto: throw Error("OpenPoseToCoco18: body model not resolved");
    }
  }
  return p;
}

std::vector<Pose2D> OpenPoseFromJson(const JsonCursor& root, const OpenPoseImportOptions& options,
                                     OpenPoseBodyModel* detected) {
  root.RequireObject();
  const JsonCursor people = root["people"];
  people.RequireArray();
  if (root.Has("version")) {
    const double version = root["version"].AsDouble();
    if (version < 1.0 || version >= 2.0)
      root["version"].Fail("unsupported OpenPose format version " + std::to_string(version) +
                           " (supported: 1.x)");
  }
  OpenPoseBodyModel model = options.model;
  if (model == OpenPoseBodyModel::kAuto) model = Detect(people, 0);
  if (detected) *detected = model;
  const KeypointFilter filter{options.image_width, options.image_height, options.min_confidence};
  std::vector<Pose2D> out;
  for (size_t i = 0; i < people.Size(); ++i) {
    const JsonCursor person = people.At(i);
    person.RequireObject();
    const JsonCursor kp = person["pose_keypoints_2d"];
    const std::vector<double> v = kp.AsDoubles();
    if (v.empty()) continue;  // OpenPose writes [] for a person without a body
    if (model == OpenPoseBodyModel::kAuto)
      kp.Fail("cannot tell the body model from " + std::to_string(v.size()) +
              " numbers (expected 54 for COCO-18 or 75 for BODY_25/BODY_25B)");
    const size_t expected = 3 * ExpectedCount(model);
    if (v.size() != expected)
      kp.Fail("expected " + std::to_string(expected) + " numbers for " + ToString(model) +
              ", got " + std::to_string(v.size()));
    Pose2D raw = OpenPoseToCoco18(v, model);
    Pose2D p;
    for (int j = 0; j < kNumJoints; ++j)
      p.joints[j] = filter.Make(raw.joints[j].px.x(), raw.joints[j].px.y(), raw.joints[j].confidence);
    if (model == OpenPoseBodyModel::kBody25B) SetNeckFromShoulders(&p);
    double sum = 0.0;
    int n = 0;
    for (const auto& k : p.joints)
      if (k.present()) sum += k.confidence, ++n;
    p.score = n ? sum / n : 0.0;
    if (n > 0) out.push_back(p);
  }
  return out;
}

std::vector<Pose2D> ImportOpenPoseFile(const fs::path& file, const OpenPoseImportOptions& options,
                                       OpenPoseBodyModel* detected) {
  const Json j = ReadJsonFile(file);
  return OpenPoseFromJson(JsonCursor(j, file.string()), options, detected);
}

OpenPoseSequence ListOpenPoseSequence(const fs::path& path) {
  FrameFiles f = ListFrameFiles(path, {".json"}, "OpenPose *.json");
  return {std::move(f.files), std::move(f.frame_numbers)};
}

CameraDetections ImportOpenPose(const fs::path& path, const std::string& camera,
                                const OpenPoseImportOptions& options, int frame_offset) {
  const OpenPoseSequence seq = ListOpenPoseSequence(path);
  CameraDetections out;
  out.camera = camera;
  OpenPoseImportOptions opt = options;
  if (opt.model == OpenPoseBodyModel::kAuto) {
    // Decide once per sequence, from the people of its first files together.
    int votes = 0;
    bool coco = false;
    for (size_t i = 0; i < std::min<size_t>(seq.files.size(), 20); ++i) {
      const Json j = ReadJsonFile(seq.files[i]);
      const JsonCursor root(j, seq.files[i].string());
      if (!root.IsObject() || !root.Has("people")) continue;
      votes += OpenPoseBody25Votes(root["people"]);
      const JsonCursor people = root["people"];
      for (size_t k = 0; k < people.Size(); ++k)
        if (people.At(k).Has("pose_keypoints_2d") && people.At(k)["pose_keypoints_2d"].Size() == 54) coco = true;
    }
    opt.model = coco ? OpenPoseBodyModel::kCoco18
                     : (votes < 0 ? OpenPoseBodyModel::kBody25B : OpenPoseBodyModel::kBody25);
  }
  for (size_t i = 0; i < seq.files.size(); ++i) {
    const int frame = seq.frame_numbers[i] + frame_offset;
    if (frame < 0) continue;
    std::vector<Pose2D> poses = ImportOpenPoseFile(seq.files[i], opt);
    if (static_cast<int>(out.frames.size()) <= frame) out.frames.resize(frame + 1);
    out.frames[frame].poses = std::move(poses);
  }
  return out;
}

}  // namespace panopose
