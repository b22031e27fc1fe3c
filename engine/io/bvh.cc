#include "engine/io/bvh.h"

#include <cctype>
#include <cstdlib>

#include <Eigen/Geometry>

#include "engine/core/angles.h"
#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace panopose {
namespace {

// Whitespace tokenizer that tracks line numbers for messages.
class Tokens {
 public:
  Tokens(const std::string& text, std::string source) : text_(text), source_(std::move(source)) {}

  bool AtEnd() {
    SkipSpace();
    return pos_ >= text_.size();
  }
  std::string Next() {
    SkipSpace();
    if (pos_ >= text_.size()) Fail("unexpected end of file");
    const size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    return text_.substr(start, pos_ - start);
  }
  void Expect(const std::string& word) {
    const std::string t = Next();
    if (t != word) Fail("expected \"" + word + "\", found \"" + t + "\"");
  }
  double Number() {
    const std::string t = Next();
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0') Fail("expected a number, found \"" + t + "\"");
    return v;
  }
  int Integer() {
    const double v = Number();
    if (v != static_cast<int>(v) || v < 0) Fail("expected a non-negative integer");
    return static_cast<int>(v);
  }
  [[noreturn]] void Fail(const std::string& what) const {
    throw Error(source_ + ": line " + std::to_string(line_) + ": " + what);
  }

 private:
  void SkipSpace() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  const std::string& text_;
  std::string source_;
  size_t pos_ = 0;
  int line_ = 1;
};

BvhChannel ParseChannel(Tokens& tok) {
  const std::string c = tok.Next();
  if (c == "Xposition") return BvhChannel::kXposition;
  if (c == "Yposition") return BvhChannel::kYposition;
  if (c == "Zposition") return BvhChannel::kZposition;
  if (c == "Xrotation") return BvhChannel::kXrotation;
  if (c == "Yrotation") return BvhChannel::kYrotation;
  if (c == "Zrotation") return BvhChannel::kZrotation;
  tok.Fail("unknown channel \"" + c + "\"");
}

// Parses the body of a joint after its name: "{ OFFSET ... CHANNELS ... children }".
void ParseJoint(Tokens& tok, BvhClip* clip, const std::string& name, int parent, bool end_site) {
  const int index = static_cast<int>(clip->joints.size());
  {
    BvhJoint j;
    j.name = name;
    j.parent = parent;
    j.end_site = end_site;
    clip->joints.push_back(j);
  }
  tok.Expect("{");
  tok.Expect("OFFSET");
  Eigen::Vector3d off;
  for (int k = 0; k < 3; ++k) off[k] = tok.Number();
  clip->joints[index].offset = off;
  if (end_site) {
    tok.Expect("}");
    return;
  }
  tok.Expect("CHANNELS");
  const int n = tok.Integer();
  if (n > 6) tok.Fail("a joint has at most 6 channels, found " + std::to_string(n));
  clip->joints[index].first_channel = clip->channel_count;
  for (int k = 0; k < n; ++k) clip->joints[index].channels.push_back(ParseChannel(tok));
  clip->channel_count += n;
  for (;;) {
    const std::string t = tok.Next();
    if (t == "}") return;
    if (t == "JOINT") {
      const std::string child = tok.Next();
      ParseJoint(tok, clip, child, index, false);
    } else if (t == "End") {
      tok.Expect("Site");
      ParseJoint(tok, clip, name + "_End", index, true);
    } else {
      tok.Fail("expected JOINT, End Site or }, found \"" + t + "\"");
    }
  }
}

}  // namespace

int BvhClip::Find(const std::string& name) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

void BvhClip::ForwardKinematics(int frame, std::vector<Eigen::Vector3d>* positions,
                                std::vector<Eigen::Matrix3d>* rotations) const {
  if (frame < 0 || frame >= frame_count)
    throw Error("BVH: frame " + std::to_string(frame) + " out of range [0, " +
                std::to_string(frame_count) + ")");
  const double* values = motion.data() + static_cast<size_t>(frame) * channel_count;
  std::vector<Eigen::Matrix3d> rot(joints.size());
  positions->assign(joints.size(), Eigen::Vector3d::Zero());
  for (size_t i = 0; i < joints.size(); ++i) {
    const BvhJoint& j = joints[i];
    Eigen::Vector3d translation = j.offset;
    Eigen::Matrix3d local = Eigen::Matrix3d::Identity();
    for (size_t c = 0; c < j.channels.size(); ++c) {
      const double v = values[j.first_channel + c];
      switch (j.channels[c]) {
        case BvhChannel::kXposition: translation.x() += v; break;
        case BvhChannel::kYposition: translation.y() += v; break;
        case BvhChannel::kZposition: translation.z() += v; break;
        case BvhChannel::kXrotation:
          local = local * Eigen::AngleAxisd(DegToRad(v), Eigen::Vector3d::UnitX()).toRotationMatrix();
          break;
        case BvhChannel::kYrotation:
          local = local * Eigen::AngleAxisd(DegToRad(v), Eigen::Vector3d::UnitY()).toRotationMatrix();
          break;
        case BvhChannel::kZrotation:
          local = local * Eigen::AngleAxisd(DegToRad(v), Eigen::Vector3d::UnitZ()).toRotationMatrix();
          break;
      }
    }
    if (j.parent < 0) {
      rot[i] = local;
      (*positions)[i] = translation;
    } else {
      rot[i] = rot[j.parent] * local;
      (*positions)[i] = (*positions)[j.parent] + rot[j.parent] * translation;
    }
  }
  if (rotations) *rotations = std::move(rot);
}

BvhClip ParseBvh(const std::string& text, const std::string& source) {
  Tokens tok(text, source);
  BvhClip clip;
  tok.Expect("HIERARCHY");
  tok.Expect("ROOT");
  const std::string root = tok.Next();
  ParseJoint(tok, &clip, root, -1, false);
  tok.Expect("MOTION");
  tok.Expect("Frames:");
  clip.frame_count = tok.Integer();
  tok.Expect("Frame");
  tok.Expect("Time:");
  clip.frame_time_s = tok.Number();
  if (!(clip.frame_time_s > 0.0)) tok.Fail("Frame Time must be positive");
  const size_t n = static_cast<size_t>(clip.frame_count) * clip.channel_count;
  clip.motion.resize(n);
  for (size_t i = 0; i < n; ++i) {
    if (tok.AtEnd())
      tok.Fail("motion data ends after " + std::to_string(i / std::max(1, clip.channel_count)) +
               " of " + std::to_string(clip.frame_count) + " frames");
    clip.motion[i] = tok.Number();
  }
  return clip;
}

BvhClip LoadBvh(const std::filesystem::path& file) {
  return ParseBvh(ReadFileToString(file), file.string());
}

}  // namespace panopose
