# Belt protocol: golden vectors, round trips, resynchronisation, per-transport framing.
sov_add_test(test_belt_protocol
  SOURCES
    test_codec.cpp
    test_stream_parser.cpp
    test_serial.cpp
    test_can.cpp
    test_usb.cpp
  DEPS sov_belt_protocol
  LABELS belt)
