# The vocabulary every pipeline stage shares: the stage interface with its budget, counters and
# health, and the typed frames that flow between stages. Stage components depend on this one;
# service/pipeline composes them.
sov_add_component(sov_stage
  SOURCES src/stage.cpp
  PUBLIC_DEPS sov_common sov_recording OpenCV::core Eigen3::Eigen)
