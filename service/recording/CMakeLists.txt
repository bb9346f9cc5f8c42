sov_add_component(sov_recording
  SOURCES src/calibration.cpp src/reader.cpp src/writer.cpp src/text_table.cpp src/png_check.cpp src/tum_trajectory.cpp
  PUBLIC_DEPS sov_common Eigen3::Eigen OpenCV::core OpenCV::imgproc OpenCV::imgcodecs
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
