sov_add_component(sov_datasets
  SOURCES src/import.cpp
  PUBLIC_DEPS sov_common
  PRIVATE_DEPS sov_recording OpenCV::imgcodecs OpenCV::imgproc)
