sov_add_test(replay_test
  SOURCES replay_test.cpp
  DEPS sov_replay sov_audio sov_datasets sov_eval sov_belt_protocol nlohmann_json::nlohmann_json OpenCV::imgcodecs
       OpenCV::imgproc
  TIMEOUT 600)
target_include_directories(replay_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
add_dependencies(replay_test sovd sov-sim)
sov_add_test(replay_reconstruction_test
  SOURCES replay_reconstruction_test.cpp
  DEPS sov_eval sov_recording OpenCV::imgcodecs
  TIMEOUT 600)
target_include_directories(replay_reconstruction_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
add_dependencies(replay_reconstruction_test sovd sov-sim)
