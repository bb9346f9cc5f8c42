sov_add_component(sov_eval
  SOURCES src/disparity_metrics.cpp src/fusion_metrics.cpp
  PUBLIC_DEPS OpenCV::core)
