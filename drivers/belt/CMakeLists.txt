# The host side of the belt link: the Transport interface and its backends (serial, SocketCAN, libusb),
# the shared state machine, a fake for tests, and make_transport(), the one place a backend is chosen.
sov_add_component(sov_belt_link
  SOURCES
    src/link_state.cpp
    src/frame_queue.cpp
    src/link_transport.cpp
    src/fake_transport.cpp
    src/status.cpp
    src/factory.cpp
    src/can_socket.cpp
    src/can_transport.cpp
    src/fd_io.cpp
    src/libusb_device.cpp
    src/serial_transport.cpp
    src/usb_transport.cpp
  PUBLIC_DEPS sov_common sov_belt_protocol
  PRIVATE_DEPS PkgConfig::LibUSB)
