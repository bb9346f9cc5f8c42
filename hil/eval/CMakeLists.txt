sov_add_component(sov_eval
  SOURCES src/disparity_metrics.cpp src/trajectory_metrics.cpp src/fusion_metrics.cpp src/percentile.cpp
          src/footprint_metrics.cpp
  PUBLIC_DEPS sov_common sov_recording OpenCV::core Eigen3::Eigen
  PRIVATE_DEPS sov_scene OpenCV::imgproc)
