# The daemon side of the belt link: scene encoding, the BeltLink scheduler, the belt log.
sov_add_test(test_belt_output
  SOURCES
    test_urgency.cpp
    test_scene_encoder.cpp
    test_belt_link.cpp
    test_belt_log.cpp
    test_wire_cost.cpp
    test_link_status.cpp
    test_scene_player.cpp
    test_link_runner.cpp
    test_null_transport.cpp
  DEPS sov_belt_output
  LABELS belt)

# End to end over a pseudo-terminal: sov-belt-play (the daemon's belt path) -> sov-belt-sim.
sov_add_test(test_belt_end_to_end
  SOURCES test_belt_end_to_end.cpp
  DEPS sov_scene sov_recording nlohmann_json::nlohmann_json OpenCV::imgproc
  LABELS belt)
target_include_directories(test_belt_end_to_end PRIVATE ${CMAKE_SOURCE_DIR}/tests/belt_sim
                                                        ${CMAKE_SOURCE_DIR}/tests/support)
add_dependencies(test_belt_end_to_end sov-belt-sim sov-belt-play sovd)
