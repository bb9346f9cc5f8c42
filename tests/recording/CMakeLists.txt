sov_add_test(recording_test
  SOURCES recording_test.cpp
  DEPS sov_recording OpenCV::imgcodecs OpenCV::imgproc)
target_include_directories(recording_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
