# sov-belt-sim as a child process over a real pseudo-terminal: the serial path end to end.
sov_add_test(test_belt_sim
  SOURCES test_belt_sim_pty.cpp test_belt_sim_cli.cpp
  DEPS sov_belt_protocol nlohmann_json::nlohmann_json
  LABELS belt)
add_dependencies(test_belt_sim sov-belt-sim)
