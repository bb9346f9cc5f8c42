# The host side of the belt link: the Transport interface and its backends (serial, SocketCAN, libusb).
sov_add_component(sov_belt_link
  SOURCES
    src/link_state.cpp
  PUBLIC_DEPS sov_common sov_belt_protocol)
