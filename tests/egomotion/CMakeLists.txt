# Egomotion: synthetic exact-motion checks on sov-sim walks, the gyro fallback, bad input, the
# KITTI odometry clip (skipped without shared data), trajectory metrics and their tool.
sov_add_test(egomotion_test
  SOURCES egomotion_test.cpp gyro_test.cpp trajectory_metrics_test.cpp
  DEPS sov_egomotion sov_eval sov_sim sov_datasets sov_recording OpenCV::imgproc
  LABELS egomotion
  TIMEOUT 300)
target_include_directories(egomotion_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/support
                                                  ${CMAKE_SOURCE_DIR}/service/egomotion/src)
add_dependencies(egomotion_test sov-eval-trajectory)
