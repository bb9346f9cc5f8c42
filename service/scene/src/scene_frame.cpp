#include "sov/scene/scene_frame.h"

#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

namespace sov::scene {
using json = nlohmann::ordered_json;  // keeps the field and stage order of FORMATS.md

std::string_view to_string(ObjectClass c) {
  switch (c) {
    case ObjectClass::kObstacle: return "obstacle";
    case ObjectClass::kWall: return "wall";
    case ObjectClass::kNegative: return "negative";
  }
  return "obstacle";
}

std::optional<ObjectClass> object_class_from_string(std::string_view s) {
  if (s == "obstacle") return ObjectClass::kObstacle;
  if (s == "wall") return ObjectClass::kWall;
  if (s == "negative") return ObjectClass::kNegative;
  return std::nullopt;
}

double azimuth_deg_of(double x, double z) {
  return std::atan2(x, z) * 180.0 / std::numbers::pi;
}

namespace {

// Fixed precision keeps the log compact and diffable: millimetres and hundredths of a degree.
double round_to(double v, double step) {
  return std::round(v / step) * step;
}

json vec(const double* v, int n, double step) {
  json a = json::array();
  for (int i = 0; i < n; ++i) a.push_back(round_to(v[i], step));
  return a;
}

}  // namespace

std::string to_json_line(const SceneFrame& f) {
  json j;
  j["t"] = f.t;
  j["frame"] = f.frame;
  if (f.ground) {
    j["ground"] = {{"normal", vec(f.ground->normal, 3, 1e-6)},
                   {"d", round_to(f.ground->d, 1e-4)},
                   {"camera_height_m", round_to(f.ground->camera_height_m, 1e-4)}};
  } else {
    j["ground"] = nullptr;
  }
  j["objects"] = json::array();
  for (const SceneObject& o : f.objects) {
    j["objects"].push_back({{"id", o.id},
                            {"class", std::string(to_string(o.object_class))},
                            {"dynamic", o.dynamic},
                            {"head_height", o.head_height},
                            {"bbox", vec(o.bbox, 4, 0.01)},
                            {"center", vec(o.center, 3, 1e-3)},
                            {"size", vec(o.size, 3, 1e-3)},
                            {"distance_m", round_to(o.distance_m, 1e-3)},
                            {"azimuth_deg", round_to(o.azimuth_deg, 0.01)}});
  }
  if (f.free_space) {
    j["free_space"] = {{"azimuth_deg", round_to(f.free_space->azimuth_deg, 0.01)},
                       {"depth_m", round_to(f.free_space->depth_m, 1e-3)},
                       {"width_m", round_to(f.free_space->width_m, 1e-3)}};
  } else {
    j["free_space"] = nullptr;
  }
  json stages = json::object();
  for (const auto& [name, ms] : f.stages_ms) stages[name] = round_to(ms, 1e-3);
  j["stages_ms"] = stages;
  j["health"] = std::string(sov::to_string(f.health));
  return j.dump();
}

namespace {

Status read_array(const json& j, const char* key, double* out, std::size_t n) {
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != n) {
    return make_error(ErrorCode::kInvalidInput, std::string("field '") + key + "' must be an array of " +
                                                    std::to_string(n) + " numbers");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!j[key][i].is_number())
      return make_error(ErrorCode::kInvalidInput, std::string("field '") + key + "' must hold numbers");
    out[i] = j[key][i].get<double>();
  }
  return {};
}

Result<double> read_number(const json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_number()) {
    return make_error(ErrorCode::kInvalidInput, std::string("field '") + key + "' must be a number");
  }
  return j[key].get<double>();
}

}  // namespace

Result<SceneFrame> parse_scene_frame(std::string_view line) {
  json j = json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) return make_error(ErrorCode::kInvalidInput, "not a JSON object");
  SceneFrame f;
  if (!j.contains("t") || !j["t"].is_number_integer())
    return make_error(ErrorCode::kInvalidInput, "field 't' must be an integer (ns)");
  f.t = j["t"].get<TimestampNs>();
  if (j.contains("frame") && j["frame"].is_number_integer()) f.frame = j["frame"].get<std::int64_t>();
  if (j.contains("ground") && !j["ground"].is_null()) {
    GroundPlane g;
    if (auto s = read_array(j["ground"], "normal", g.normal, 3); !s) return s.error();
    auto d = read_number(j["ground"], "d");
    if (!d) return d.error();
    g.d = *d;
    auto h = read_number(j["ground"], "camera_height_m");
    if (!h) return h.error();
    g.camera_height_m = *h;
    f.ground = g;
  }
  if (j.contains("objects")) {
    if (!j["objects"].is_array())
      return make_error(ErrorCode::kInvalidInput, "field 'objects' must be an array");
    for (const json& o : j["objects"]) {
      SceneObject obj;
      if (!o.is_object() || !o.contains("id") || !o["id"].is_number_integer()) {
        return make_error(ErrorCode::kInvalidInput, "object without an integer 'id'");
      }
      obj.id = o["id"].get<int>();
      const auto cls = o.contains("class") && o["class"].is_string()
                           ? object_class_from_string(o["class"].get<std::string>())
                           : std::nullopt;
      if (!cls)
        return make_error(ErrorCode::kInvalidInput, "object 'class' must be obstacle, wall or negative");
      obj.object_class = *cls;
      obj.dynamic = o.value("dynamic", false);
      obj.head_height = o.value("head_height", false);
      if (auto s = read_array(o, "bbox", obj.bbox, 4); !s) return s.error();
      if (auto s = read_array(o, "center", obj.center, 3); !s) return s.error();
      if (auto s = read_array(o, "size", obj.size, 3); !s) return s.error();
      auto dist = read_number(o, "distance_m");
      if (!dist) return dist.error();
      obj.distance_m = *dist;
      auto az = read_number(o, "azimuth_deg");
      if (!az) return az.error();
      obj.azimuth_deg = *az;
      f.objects.push_back(obj);
    }
  }
  if (j.contains("free_space") && !j["free_space"].is_null()) {
    FreeSpace fs;
    auto az = read_number(j["free_space"], "azimuth_deg");
    if (!az) return az.error();
    auto depth = read_number(j["free_space"], "depth_m");
    if (!depth) return depth.error();
    auto width = read_number(j["free_space"], "width_m");
    if (!width) return width.error();
    fs = {*az, *depth, *width};
    f.free_space = fs;
  }
  if (j.contains("stages_ms") && j["stages_ms"].is_object()) {
    for (const auto& [name, ms] : j["stages_ms"].items()) {
      if (ms.is_number()) f.stages_ms.emplace_back(name, ms.get<double>());
    }
  }
  if (j.contains("health") && j["health"].is_string()) {
    const std::string h = j["health"].get<std::string>();
    f.health = h == "ok" ? Health::kOk : h == "degraded" ? Health::kDegraded : Health::kFault;
  }
  return f;
}

}  // namespace sov::scene
