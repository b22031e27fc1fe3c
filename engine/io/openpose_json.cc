#include "engine/io/openpose_json.h"

#include <cstdio>
#include <fstream>

#include "engine/core/error.h"

namespace panopose {

std::string OpenPoseFileName(const std::string& name, int frame) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "_%012d_keypoints.json", frame);
  return name + buf;
}

Json OpenPoseFrameToJson(const std::vector<OpenPosePerson>& people) {
  Json j;
  j["version"] = 1.3;
  j["people"] = Json::array();
  for (const OpenPosePerson& p : people) {
    Json kp = Json::array();
    for (const OpenPoseKeypoint& k : p.body) {
      // Rounded to 1/1000 px / 1e-4 so files are compact and platform-stable.
      kp.push_back(std::round(k.x * 1000.0) / 1000.0);
      kp.push_back(std::round(k.y * 1000.0) / 1000.0);
      kp.push_back(std::round(k.confidence * 10000.0) / 10000.0);
    }
    Json person;
    person["person_id"] = {-1};
    person["pose_keypoints_2d"] = kp;
    person["face_keypoints_2d"] = Json::array();
    person["hand_left_keypoints_2d"] = Json::array();
    person["hand_right_keypoints_2d"] = Json::array();
    person["pose_keypoints_3d"] = Json::array();
    person["face_keypoints_3d"] = Json::array();
    person["hand_left_keypoints_3d"] = Json::array();
    person["hand_right_keypoints_3d"] = Json::array();
    j["people"].push_back(person);
  }
  return j;
}

void WriteOpenPoseFrame(const std::filesystem::path& file,
                        const std::vector<OpenPosePerson>& people) {
  std::ofstream out(file, std::ios::binary);
  out << OpenPoseFrameToJson(people).dump() << "\n";
  if (!out) throw Error(file.string() + ": cannot write");
}

std::vector<OpenPosePerson> ReadOpenPoseFrame(const std::filesystem::path& file) {
  const Json j = ReadJsonFile(file);
  const JsonCursor root(j, file.string());
  std::vector<OpenPosePerson> out;
  const JsonCursor people = root["people"];
  for (size_t i = 0; i < people.Size(); ++i) {
    const JsonCursor kp = people.At(i)["pose_keypoints_2d"];
    const std::vector<double> v = kp.AsDoubles();
    if (v.size() != 3 * kNumJoints)
      kp.Fail("expected " + std::to_string(3 * kNumJoints) + " numbers (COCO-18), got " +
              std::to_string(v.size()));
    OpenPosePerson p;
    for (int k = 0; k < kNumJoints; ++k) p.body[k] = {v[3 * k], v[3 * k + 1], v[3 * k + 2]};
    out.push_back(p);
  }
  return out;
}

}  // namespace panopose
