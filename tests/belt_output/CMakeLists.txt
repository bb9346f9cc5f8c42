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
  DEPS sov_belt_output
  LABELS belt)
