#pragma once
// \brief The scene model of one frame: what segmentation found and audio and the belt encode.
// Serialised as one line of the scene log, and as one line of a recording's gt/objects.jsonl
// (FORMATS.md, "Scene frame"). Coordinates: the left rectified camera frame, x right, y down,
// z forward, metres. Azimuth: degrees, 0 ahead, positive to the right (+x).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sov/common/health.h"
#include "sov/common/result.h"
#include "sov/common/time.h"

namespace sov::scene {

enum class ObjectClass { kObstacle, kWall, kNegative };

std::string_view to_string(ObjectClass c);
std::optional<ObjectClass> object_class_from_string(std::string_view s);

/// \brief normal . X + d = 0 on the ground, normal pointing up (towards the camera, so -y-ish).
struct GroundPlane {
  double normal[3] = {0, -1, 0};
  double d = 0;
  double camera_height_m = 0;
};

struct SceneObject {
  int id = 0;
  ObjectClass object_class = ObjectClass::kObstacle;
  bool dynamic = false;
  bool head_height = false;
  double bbox[4] = {0, 0, 0, 0};  ///< u0, v0, u1, v1 pixels in the left rectified image
  double center[3] = {0, 0, 0};   ///< metres, camera frame
  double size[3] = {0, 0, 0};     ///< width (x), height (y), depth extent (z), metres
  double distance_m = 0;
  double azimuth_deg = 0;
};

struct FreeSpace {
  double azimuth_deg = 0;
  double depth_m = 0;
  double width_m = 0;
};

struct SceneFrame {
  TimestampNs t = 0;
  std::int64_t frame = 0;
  std::optional<GroundPlane> ground;
  std::vector<SceneObject> objects;
  std::optional<FreeSpace> free_space;
  std::vector<std::pair<std::string, double>> stages_ms;  ///< in pipeline order
  Health health = Health::kOk;
};

/// One JSON line (no trailing newline) in the scene-frame layout of FORMATS.md.
std::string to_json_line(const SceneFrame& frame);

/// Parses one scene-frame line; the error says which field is wrong.
Result<SceneFrame> parse_scene_frame(std::string_view line);

/// Azimuth of a camera-frame point, degrees (0 ahead, positive right).
double azimuth_deg_of(double x, double z);

}  // namespace sov::scene
