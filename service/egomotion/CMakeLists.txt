# 6-DOF stereo egomotion with the IMU gyro as prior and fallback (the paper's section 3.2 (2)).
sov_add_component(sov_egomotion
  SOURCES src/egomotion_stage.cpp src/stereo_features.cpp src/motion_solver.cpp src/gyro.cpp
  PUBLIC_DEPS sov_stage sov_common sov_recording OpenCV::core Eigen3::Eigen
  PRIVATE_DEPS OpenCV::imgproc OpenCV::video)
