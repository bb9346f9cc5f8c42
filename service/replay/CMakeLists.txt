sov_add_component(sov_replay
  SOURCES src/replay.cpp src/replay_outputs.cpp src/belt_log_output.cpp src/live_belt.cpp
  PUBLIC_DEPS sov_pipeline sov_recording sov_scene
  PRIVATE_DEPS sov_belt_output sov_audio OpenCV::imgcodecs)
