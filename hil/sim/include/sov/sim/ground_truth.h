#pragma once
// \brief Ground truth of one frame: depth and disparity images, and the scene frame written to
// gt/objects.jsonl.
//
// What objects.jsonl lists, per frame: every object with at least one pixel of the left image
// (cam0) whose 3-D point lies inside the volume of interest (VOI). The VOI is a box in the heading
// frame at the camera's foot point on the ground (forward = the optical axis projected on the
// ground plane, up = the ground normal): 0..5 m forward, +-2.5 m sideways, from 2 m below to 2.2 m
// above the ground. For each listed object:
//   bbox         [u0, v0, u1, v1] of ALL its visible pixels in the left image (pixel corners:
//                u1 = last column + 1), also those outside the VOI;
//   center/size  centre and extent of the camera-frame axis-aligned box around its visible points
//                inside the VOI;
//   distance_m   Euclidean distance from cam0 to its nearest visible point inside the VOI;
//   azimuth_deg  azimuth of `center` (0 ahead, + right), sov::scene::azimuth_deg_of(x, z);
//   class, dynamic, head_height, id from the scene.
// ground: the world plane z = 0 in the camera frame. free_space: true_free_space() below.

#include <optional>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "sov/common/time.h"
#include "sov/scene/labels.h"
#include "sov/scene/scene_frame.h"
#include "sov/scene/volume_of_interest.h"
#include "sov/sim/renderer.h"
#include "sov/sim/scene.h"

namespace sov::sim {

using scene::VolumeOfInterest;

/// \brief Free-space search: corridors at least min_width_m wide, azimuths -max..+max in 1 deg steps.
struct FreeSpaceOptions {
  double min_width_m = 0.9;
  double max_width_m = 5.0;
  double max_azimuth_deg = 40;  ///< inside the 84.9 deg field of view
  double step_deg = 1.0;
};

/// \brief The ground plane z = 0 in the camera frame: normal up (towards the camera), d = height.
scene::GroundPlane ground_plane_in_camera(const Eigen::Isometry3d& T_world_cam);

/// \brief The true best free direction from the scene geometry (not from pixels). In the ground
/// plane, from the camera's foot point, for each azimuth a (relative to the heading, + right) the
/// corridor of width min_width_m along a is free up to depth(a) <= VOI forward, where blockers are
/// the footprints (xy bounds) of every primitive reaching into 0.05..up_m above the ground and of
/// every pit. The result is the azimuth closest to 0 among those with the largest depth (a full
/// 5 m when one is free), its depth, and the widest corridor (<= max_width_m, 5 cm steps) around
/// it free to that depth. nullopt when every corridor is blocked at 0 m.
std::optional<scene::FreeSpace> true_free_space(const SceneSnapshot& snapshot,
                                                const Eigen::Isometry3d& T_world_cam,
                                                const VolumeOfInterest& voi = {},
                                                const FreeSpaceOptions& options = {});

/// \brief The depth (m, at most voi.forward_m) up to which the corridor of width_m along azimuth_deg
/// (relative to the heading, + right) from the camera's foot point is free of the blockers
/// true_free_space uses; 0 when it is blocked at once.
double true_corridor_depth(const SceneSnapshot& snapshot, const Eigen::Isometry3d& T_world_cam,
                           double azimuth_deg, double width_m, const VolumeOfInterest& voi = {});

/// \brief The scene frame of cam0's view (see the header comment for what it lists).
scene::SceneFrame extract_scene_frame(const Scene& scene, const SceneSnapshot& snapshot,
                                      const CameraModel& camera, const Eigen::Isometry3d& T_world_cam0,
                                      const View& left, TimestampNs t, std::int64_t frame,
                                      const VolumeOfInterest& voi = {});

/// \brief Depth in millimetres, rounded, uint16; 0 where the depth is 0 or beyond 65.535 m.
cv::Mat depth_to_mm_u16(const cv::Mat& depth_m);
/// \brief Disparity f*b/z times 256, rounded, uint16; 0 where no depth or it would overflow.
cv::Mat depth_to_disparity_u16(const cv::Mat& depth_m, const CameraModel& camera);
/// \brief A view's ids (CV_32S) as scene labels (sov/scene/labels.h): sky 0, ground 65535, an
/// object its id.
cv::Mat ids_to_labels_u16(const cv::Mat& ids);

}  // namespace sov::sim
