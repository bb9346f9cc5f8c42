#pragma once
// \brief Ray-cast renderer of a rectified stereo pair: pinhole cameras with square pixels and no
// distortion, Lambertian shading of band-limited procedural texture, a sky gradient, and a small
// deterministic per-pixel sensor noise. Every pixel is independent, so the rows are rendered in
// parallel and the result does not depend on the thread count.

#include <cstdint>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "sov/sim/scene.h"

namespace sov::sim {

/// \brief The rig's intrinsics: focal length 700 px at 1280 px width (84.9 deg horizontal field of
/// view), scaled with the width; principal point at the image centre; 15 cm baseline.
struct CameraModel {
  int width = 1280;
  int height = 720;
  double f_px = 700;
  double cx = 640;
  double cy = 360;
  double baseline_m = 0.15;

  static constexpr double kFocalAt1280 = 700;
  static constexpr double kBaselineM = 0.15;
  static CameraModel for_size(int width, int height);
  double hfov_deg() const;
};

/// \brief Sky has id -1, the ground 0, objects their SimObject::id.
inline constexpr int kSkyId = -1;
inline constexpr int kGroundId = 0;

/// \brief One rendered camera.
struct View {
  cv::Mat grey;   ///< CV_8UC1
  cv::Mat depth;  ///< CV_32FC1, depth along the optical axis in metres, 0 where sky
  cv::Mat ids;    ///< CV_32SC1, kSkyId, kGroundId or an object id
};

struct RenderOptions {
  int threads = 0;                ///< 0: std::thread::hardware_concurrency()
  std::uint64_t noise_key = 0;    ///< seeds the sensor noise; 0 renders without noise
  double noise_sigma_grey = 0.8;  ///< standard deviation of the sensor noise, grey levels
  /// Point the texture level of detail is measured from; the rig's midpoint for a stereo pair so
  /// that both cameras see exactly the same surface pattern.
  Eigen::Vector3d lod_origin = Eigen::Vector3d::Zero();
};

/// \brief Renders one view from the camera pose T_world_cam.
View render_view(const Scene& scene, const SceneSnapshot& snapshot, const CameraModel& camera,
                 const Eigen::Isometry3d& T_world_cam, const RenderOptions& options);

/// \brief Renders cam0 and cam1 (cam1 = cam0 moved by the baseline along its +x); the noise of the
/// two differs (noise_key and noise_key + 1).
void render_stereo(const Scene& scene, const SceneSnapshot& snapshot, const CameraModel& camera,
                   const Eigen::Isometry3d& T_world_cam0, int threads, std::uint64_t noise_key, View* left,
                   View* right);

/// Pose of cam1 given cam0's.
Eigen::Isometry3d cam1_pose(const Eigen::Isometry3d& T_world_cam0, double baseline_m);

}  // namespace sov::sim
