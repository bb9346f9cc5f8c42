# The belt's firmware core (docs/belt-protocol.md, sections 6 and 10): deframing, message handling,
# link supervision and rendering of scenes to actuator patterns. Same rules as sov_belt_protocol: no
# heap, no exceptions, no OS, no clock of its own (the caller passes the time in ms); nothing from the
# rest of the repository but sov_belt_protocol. belt-protocol/cortex-m4/build.sh cross-builds it.
sov_add_component(sov_belt_firmware
  SOURCES
    src/firmware.cpp
    src/layout.cpp
    src/output_queue.cpp
    src/patterns.cpp
    src/renderer.cpp
    src/supervisor.cpp
  PUBLIC_DEPS sov_belt_protocol)
target_compile_options(sov_belt_firmware PRIVATE -fno-exceptions -fno-rtti)
