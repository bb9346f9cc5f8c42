# The daemon's supervision pieces (issue 8): heartbeats and their deadlines, the single-slot
# mailbox, stage guards with their overrun policies, systemd notify (libsystemd for the watchdog
# settings; the messages sent without blocking), fault injection,
# the IMU buffer, the wearer's buttons, the paced volume sink. service/daemon wires them.
sov_add_component(sov_supervisor
  SOURCES
    src/heartbeat.cpp
    src/systemd_notifier.cpp
    src/notify_socket.cpp
    src/fault_injection.cpp
    src/stage_guard.cpp
    src/imu_buffer.cpp
    src/wearer_controls.cpp
    src/wearer_sink.cpp
  PUBLIC_DEPS sov_common sov_stage sov_recording sov_audio sov_device sov_config sov_gpio
  PRIVATE_DEPS PkgConfig::Systemd)
