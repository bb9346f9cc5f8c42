# The daemon side of the haptic belt link (issue 5): the scene model encoded as belt SceneFrames,
# and BeltLink, the scheduler that owns a belt transport (rate limit, alerts first, staleness,
# heartbeats, Config, the belt's status, link health).
sov_add_component(sov_belt_output
  SOURCES
    src/urgency.cpp
    src/scene_encoder.cpp
    src/belt_link.cpp
    src/null_transport.cpp
    src/belt_log.cpp
    src/wire_cost.cpp
    src/link_status.cpp
    src/scene_player.cpp
    src/link_runner.cpp
  PUBLIC_DEPS sov_scene sov_belt_link sov_belt_protocol sov_common Threads::Threads)
