sov_add_component(sov_scene
  SOURCES src/scene_frame.cpp src/scene_file.cpp
  PUBLIC_DEPS sov_common
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
