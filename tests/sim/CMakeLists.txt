# sov-sim tests: ground truth checked against itself, IMU against the motion, recordings, the CLI.
sov_add_test(test_sim
  SOURCES test_ground_truth.cpp test_imu.cpp test_recording.cpp
  DEPS sov_sim
  LABELS sim
  TIMEOUT 300)
add_dependencies(test_sim sov-sim)
