# Pure belt protocol library, shared with the belt firmware: no heap, no exceptions, no OS calls and
# nothing from the rest of this repository (cortex-m4/build.sh proves it on the target).
sov_add_component(sov_belt_protocol
  SOURCES
    src/can.cpp
    src/cobs.cpp
    src/crc16.cpp
    src/protocol.cpp
    src/stream_parser.cpp
    src/usb.cpp)
target_compile_options(sov_belt_protocol PRIVATE -fno-exceptions -fno-rtti)
add_subdirectory(firmware)
