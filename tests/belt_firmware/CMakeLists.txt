# The belt firmware core (host build): placement, rendering, patterns, supervision, message handling.
sov_add_test(test_belt_firmware
  SOURCES
    test_layout.cpp
    test_patterns.cpp
    test_renderer.cpp
    test_firmware.cpp
  DEPS sov_belt_firmware
  LABELS belt)
