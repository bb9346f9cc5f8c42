sov_add_test(replay_test
  SOURCES replay_test.cpp
  DEPS sov_replay sov_datasets sov_eval OpenCV::imgcodecs OpenCV::imgproc
  TIMEOUT 600)
target_include_directories(replay_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
add_dependencies(replay_test sovd)
