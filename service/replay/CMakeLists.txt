sov_add_component(sov_replay
  SOURCES src/replay.cpp src/replay_outputs.cpp
  PUBLIC_DEPS sov_pipeline sov_recording sov_scene
  PRIVATE_DEPS sov_audio OpenCV::imgcodecs)
