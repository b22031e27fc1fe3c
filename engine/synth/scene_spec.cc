#include "engine/synth/scene_spec.h"

#include <cstdio>

#include "engine/core/error.h"

namespace panopose::synth {
namespace {

Colour ReadColour(const JsonCursor& c) {
  if (c.raw().is_string()) {
    const std::string s = c.AsString();
    unsigned r = 0, g = 0, b = 0;
    if (s.size() != 7 || s[0] != '#' || std::sscanf(s.c_str() + 1, "%02x%02x%02x", &r, &g, &b) != 3)
      c.Fail("expected a colour \"#rrggbb\" or [r, g, b] (0..255), got \"" + s + "\"");
    return {r / 255.0, g / 255.0, b / 255.0};
  }
  const auto a = c.AsFixed<3>();
  for (double v : a)
    if (v < 0 || v > 255) c.Fail("colour components must lie in 0..255");
  return {a[0] / 255.0, a[1] / 255.0, a[2] / 255.0};
}

Eigen::Vector2d ReadVec2(const JsonCursor& c) {
  const auto a = c.AsFixed<2>();
  return {a[0], a[1]};
}
Eigen::Vector3d ReadVec3(const JsonCursor& c) {
  const auto a = c.AsFixed<3>();
  return {a[0], a[1], a[2]};
}
Eigen::Vector4d ReadRect(const JsonCursor& c) {
  const auto a = c.AsFixed<4>();
  if (!(a[0] < a[1]) || !(a[2] < a[3])) c.Fail("expected [x0, x1, y0, y1] with x0 < x1 and y0 < y1");
  return {a[0], a[1], a[2], a[3]};
}

double Positive(const JsonCursor& c) {
  const double v = c.AsDouble();
  if (!(v > 0)) c.Fail("must be positive, got " + std::to_string(v));
  return v;
}

double InRange(const JsonCursor& c, double lo, double hi) {
  const double v = c.AsDouble();
  if (!(v >= lo && v <= hi))
    c.Fail("must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
           std::to_string(v));
  return v;
}

BoxSpec ReadBox(const JsonCursor& c) {
  c.RequireObject();
  c.CheckKnownKeys({"centre", "size", "base_z", "yaw_deg", "colour", "texture"});
  BoxSpec b;
  b.centre = ReadVec2(c["centre"]);
  b.size = ReadVec3(c["size"]);
  if (!(b.size.minCoeff() > 0)) c["size"].Fail("box sizes must be positive");
  if (c.Has("base_z")) b.base_z = c["base_z"].AsDouble();
  if (c.Has("yaw_deg")) b.yaw_deg = c["yaw_deg"].AsDouble();
  if (c.Has("colour")) b.colour = ReadColour(c["colour"]);
  b.texture = c.GetString("texture", b.texture);
  if (b.texture != "crate" && b.texture != "plain" && b.texture != "fabric")
    c["texture"].Fail("unknown texture \"" + b.texture + "\" (expected crate, plain or fabric)");
  return b;
}

std::vector<BoxSpec> ReadBoxes(const JsonCursor& c) {
  std::vector<BoxSpec> out;
  for (size_t i = 0; i < c.Size(); ++i) out.push_back(ReadBox(c.At(i)));
  return out;
}

MotionSpec ReadMotion(const JsonCursor& c, const std::filesystem::path& base_dir) {
  c.RequireObject();
  c.CheckKnownKeys({"kind", "speed_mps", "start_s", "position", "offset", "heading_deg", "from",
                    "to", "centre", "half_size", "rotation_deg", "bounds", "seed", "file", "loop",
                    "scale", "required"});
  MotionSpec m;
  m.kind = c["kind"].AsString();
  if (m.kind != "stand" && m.kind != "line" && m.kind != "figure8" && m.kind != "random_walk" &&
      m.kind != "bvh")
    c["kind"].Fail("unknown motion \"" + m.kind +
                   "\" (expected stand, line, figure8, random_walk or bvh)");
  if (c.Has("speed_mps")) m.speed_mps = InRange(c["speed_mps"], 0.05, 5.0);
  if (c.Has("start_s")) m.start_s = c["start_s"].AsDouble();
  if (c.Has("position")) m.position = ReadVec2(c["position"]);
  if (c.Has("offset")) m.position = ReadVec2(c["offset"]);
  if (c.Has("heading_deg")) m.heading_deg = c["heading_deg"].AsDouble();
  if (c.Has("from")) m.from = ReadVec2(c["from"]);
  if (c.Has("to")) m.to = ReadVec2(c["to"]);
  if (m.kind == "line" && (m.from - m.to).norm() < 0.2)
    c.Fail("a line motion needs \"from\" and \"to\" at least 0.2 m apart");
  if (c.Has("centre")) m.centre = ReadVec2(c["centre"]);
  if (c.Has("half_size")) m.half_size = ReadVec2(c["half_size"]);
  if (m.half_size.minCoeff() <= 0.1) c["half_size"].Fail("half sizes must exceed 0.1 m");
  if (c.Has("rotation_deg")) m.rotation_deg = c["rotation_deg"].AsDouble();
  if (c.Has("bounds")) m.bounds = ReadRect(c["bounds"]);
  if (c.Has("seed")) m.seed = static_cast<uint64_t>(c["seed"].AsInt());
  if (m.kind == "bvh") {
    const std::string f = c["file"].AsString();
    m.bvh_file = std::filesystem::path(f).is_absolute() ? std::filesystem::path(f) : base_dir / f;
  }
  m.loop = c.GetBool("loop", m.loop);
  if (c.Has("scale")) m.bvh_scale = Positive(c["scale"]);
  m.bvh_required = c.GetBool("required", m.bvh_required);
  return m;
}

PersonSpec ReadPerson(const JsonCursor& c, size_t index, const std::filesystem::path& base_dir) {
  c.RequireObject();
  c.CheckKnownKeys({"name", "height_m", "proportions", "colours", "long_sleeves", "motion"});
  PersonSpec p;
  p.name = c.GetString("name", "person" + std::to_string(index));
  if (c.Has("height_m")) p.height_m = InRange(c["height_m"], 0.8, 2.3);
  if (c.Has("proportions")) {
    const JsonCursor r = c["proportions"];
    r.RequireObject();
    r.CheckKnownKeys({"arm", "leg", "shoulder", "hip", "girth"});
    if (r.Has("arm")) p.arm_ratio = InRange(r["arm"], 0.6, 1.5);
    if (r.Has("leg")) p.leg_ratio = InRange(r["leg"], 0.6, 1.5);
    if (r.Has("shoulder")) p.shoulder_ratio = InRange(r["shoulder"], 0.6, 1.5);
    if (r.Has("hip")) p.hip_ratio = InRange(r["hip"], 0.6, 1.5);
    if (r.Has("girth")) p.girth = InRange(r["girth"], 0.6, 1.8);
  }
  if (c.Has("colours")) {
    const JsonCursor k = c["colours"];
    k.RequireObject();
    k.CheckKnownKeys({"top", "bottom", "skin", "hair", "shoes"});
    if (k.Has("top")) p.top = ReadColour(k["top"]);
    if (k.Has("bottom")) p.bottom = ReadColour(k["bottom"]);
    if (k.Has("skin")) p.skin = ReadColour(k["skin"]);
    if (k.Has("hair")) p.hair = ReadColour(k["hair"]);
    if (k.Has("shoes")) p.shoes = ReadColour(k["shoes"]);
  }
  p.long_sleeves = c.GetBool("long_sleeves", p.long_sleeves);
  p.motion = ReadMotion(c["motion"], base_dir);
  return p;
}

}  // namespace

SceneSpec SceneSpecFromJson(const JsonCursor& root, const std::filesystem::path& base_dir) {
  root.RequireObject();
  root.CheckKnownKeys({"schema", "version", "name", "description", "rig", "resolution", "fps",
                       "frames", "seed", "surroundings", "occluders", "people", "detector_noise"});
  if (root.Has("version") && root["version"].AsInt() > 1)
    root["version"].Fail("scene format version is newer than this build supports (1)");
  SceneSpec s;
  s.source = root.source();
  s.base_dir = base_dir;
  s.name = root.GetString("name", s.name);
  if (root.Has("rig")) {
    const JsonCursor r = root["rig"];
    r.RequireObject();
    r.CheckKnownKeys({"baseline_m", "height_m", "evaluation"});
    if (r.Has("baseline_m")) s.rig.baseline_m = InRange(r["baseline_m"], 0.05, 50.0);
    if (r.Has("height_m")) s.rig.height_m = InRange(r["height_m"], 0.1, 10.0);
    if (r.Has("evaluation")) {
      const JsonCursor e = r["evaluation"];
      e.CheckKnownKeys({"position", "yaw_deg"});
      s.rig.evaluation_position = ReadVec3(e["position"]);
      if (e.Has("yaw_deg")) s.rig.evaluation_yaw_deg = e["yaw_deg"].AsDouble();
    }
  }
  if (root.Has("resolution")) {
    const JsonCursor r = root["resolution"];
    const auto wh = r.AsFixed<2>();
    s.width = static_cast<int>(wh[0]);
    s.height = static_cast<int>(wh[1]);
    if (s.width != wh[0] || s.height != wh[1] || s.width < 32 || s.width > 16384)
      r.Fail("expected [width, height] as integers, width in 32..16384");
    if (s.width != 2 * s.height) r.Fail("an equirect image must be twice as wide as high");
    if (s.width % 2 != 0) r.Fail("width must be even (video encoders need it)");
  }
  if (root.Has("fps")) s.fps = InRange(root["fps"], 1.0, 240.0);
  if (root.Has("frames")) {
    s.frames = root["frames"].AsInt();
    if (s.frames < 1 || s.frames > 1000000) root["frames"].Fail("must lie in 1..1000000");
  }
  if (root.Has("seed")) {
    const double v = root["seed"].AsDouble();
    if (v < 0 || v != static_cast<double>(static_cast<uint64_t>(v)))
      root["seed"].Fail("must be a non-negative integer");
    s.seed = static_cast<uint64_t>(v);
  }
  if (root.Has("surroundings")) {
    const JsonCursor c = root["surroundings"];
    c.RequireObject();
    c.CheckKnownKeys({"kind", "room", "floor", "floor_colour", "wall_colour", "furniture",
                      "panorama"});
    SurroundingsSpec& g = s.surroundings;
    g.kind = c.GetString("kind", g.kind);
    if (g.kind != "room" && g.kind != "outdoor")
      c["kind"].Fail("unknown surroundings \"" + g.kind + "\" (expected room or outdoor)");
    if (g.kind == "outdoor") g.floor = "paving";
    if (c.Has("room")) {
      const JsonCursor r = c["room"];
      r.CheckKnownKeys({"rect", "height_m"});
      if (r.Has("rect")) g.room_rect = ReadRect(r["rect"]);
      if (r.Has("height_m")) g.room_height_m = InRange(r["height_m"], 1.8, 30.0);
    }
    g.floor = c.GetString("floor", g.floor);
    if (g.floor != "tiles" && g.floor != "wood" && g.floor != "carpet" && g.floor != "paving" &&
        g.floor != "grass" && g.floor != "asphalt")
      c["floor"].Fail("unknown floor \"" + g.floor +
                      "\" (expected tiles, wood, carpet, paving, grass or asphalt)");
    if (c.Has("floor_colour")) g.floor_colour = ReadColour(c["floor_colour"]);
    if (c.Has("wall_colour")) g.wall_colour = ReadColour(c["wall_colour"]);
    if (c.Has("furniture")) g.furniture = ReadBoxes(c["furniture"]);
    if (c.Has("panorama")) {
      const JsonCursor p = c["panorama"];
      p.CheckKnownKeys({"file", "yaw_deg", "required"});
      const std::string f = p["file"].AsString();
      g.panorama = std::filesystem::path(f).is_absolute() ? std::filesystem::path(f) : base_dir / f;
      if (p.Has("yaw_deg")) g.panorama_yaw_deg = p["yaw_deg"].AsDouble();
      g.panorama_required = p.GetBool("required", false);
    }
  }
  if (root.Has("occluders")) s.occluders = ReadBoxes(root["occluders"]);
  if (root.Has("people")) {
    const JsonCursor p = root["people"];
    p.RequireArray();
    if (p.Size() > 250) p.Fail("at most 250 people (instance masks are 8-bit)");
    for (size_t i = 0; i < p.Size(); ++i) s.people.push_back(ReadPerson(p.At(i), i, base_dir));
  }
  s.detector_noise = root.GetString("detector_noise", s.detector_noise);
  if (s.detector_noise != "clean" && s.detector_noise != "openpose-like" &&
      s.detector_noise != "hard")
    root["detector_noise"].Fail("unknown detector noise preset \"" + s.detector_noise +
                                "\" (expected clean, openpose-like or hard)");
  return s;
}

SceneSpec LoadSceneSpec(const std::filesystem::path& file) {
  const Json j = ReadJsonFile(file);
  return SceneSpecFromJson(JsonCursor(j, file.string()), file.parent_path());
}

}  // namespace panopose::synth
