sov_add_executable(sovd
  SOURCES src/main.cpp src/replay_command.cpp
  DEPS sov_replay sov_common)
