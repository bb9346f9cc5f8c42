#pragma once
// \brief The scene model of one frame (scene::SceneFrame, FORMATS.md "Scene frame") as the belt's
// SceneFrame (docs/belt-protocol.md 3.1): classes and flags, azimuth / elevation of each object's
// centre, distance, size, urgency, confidence, the best free direction, alerts and mode, at most
// kMaxObjects objects, most urgent first, quantised and clamped by sov/belt/quantise.hpp.
//
// Both frames measure azimuth from the camera's forward axis, positive to the wearer's right (+x);
// elevation is positive up (-y in the camera frame). The encoder keeps each object's previous
// distance by id, so the closing speed of an object seen in consecutive frames feeds its urgency and
// the Approaching alert.

#include <cstdint>
#include <optional>
#include <unordered_map>

#include "sov/belt/protocol.hpp"
#include "sov/belt_output/urgency.h"
#include "sov/scene/scene_frame.h"

namespace sov::belt_output {

struct EncoderConfig {
  belt::Mode mode = belt::Mode::kWalk;
  UrgencyConfig urgency;
  /// The walking corridor: an object is in it when it is ahead and its nearest side is within this
  /// of the optical axis (|x| - width/2 <= path_half_width_m).
  double path_half_width_m = 0.5;
  /// Holes and head-height obstacles in the corridor nearer than this raise DropAhead / HeadHeight.
  double alert_distance_m = 3.0;
  /// A dynamic object in the corridor whose time to contact is below this raises Approaching.
  double approach_ttc_s = 3.0;
  /// A free direction shorter than this (or none) raises PathBlocked.
  double min_free_depth_m = 1.0;
  /// Object confidence from the frame's health (the scene model has no per-object confidence).
  double confidence_ok = 1.0;
  double confidence_degraded = 0.6;
  double confidence_fault = 0.25;
  /// Closing speed only from a sighting of the same id at most this long before.
  double max_track_gap_s = 0.5;
  /// Weight of the newest speed sample in the smoothed closing speed (0..1].
  double closing_speed_smoothing = 0.5;
};

class SceneEncoder {
 public:
  explicit SceneEncoder(EncoderConfig config = {});

  /// \brief Encodes the frame; age_ms is 0 (BeltLink sets it when it sends). Updates the tracks.
  belt::SceneFrame encode(const scene::SceneFrame& frame);

  /// The closing speed last estimated for an object id (m/s, > 0 = closer), if any.
  std::optional<double> closing_speed_mps(int id) const;

  const EncoderConfig& config() const { return config_; }

 private:
  struct Track {
    TimestampNs t = 0;
    double distance_m = 0;
    std::optional<double> closing_mps;
  };
  std::optional<double> update_track(const scene::SceneObject& o, TimestampNs t,
                                     std::unordered_map<int, Track>& next) const;

  EncoderConfig config_;
  std::unordered_map<int, Track> tracks_;
};

/// \brief Belt class of a scene object: obstacle -> Obstacle, wall -> Wall, negative -> Hole.
belt::ObjectClass belt_class(scene::ObjectClass c);

/// \brief Degrees above the horizontal through the camera of the camera-frame point (x, y, z).
double elevation_deg_of(double x, double y, double z);

}  // namespace sov::belt_output
