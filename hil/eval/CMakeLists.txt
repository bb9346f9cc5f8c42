sov_add_component(sov_eval
  SOURCES src/disparity_metrics.cpp src/trajectory_metrics.cpp src/fusion_metrics.cpp src/percentile.cpp
          src/scene_metrics.cpp src/footprint_metrics.cpp
  PUBLIC_DEPS sov_common sov_recording sov_scene OpenCV::core Eigen3::Eigen
  PRIVATE_DEPS OpenCV::imgproc)
