#pragma once
// \brief One GenICam camera opened through Aravis: discovery by id, configuration (pixel format,
// region, frame rate), a stream with its pool of buffers, and a pop with a deadline. RAII: the
// destructor stops acquisition and releases the camera. Aravis types stay inside the .cpp.

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "sov/common/result.h"
#include "sov/common/time.h"

namespace sov::camera {

/// \brief What to open and how to configure it.
struct AravisRequest {
  std::string device_id;  ///< device id, serial number or address; empty: the first camera found
  int width = 1280;       ///< whole frame (both images when side by side)
  int height = 720;
  double fps = 15.0;
  int buffer_count = 8;
  bool packet_socket = true;  ///< see AravisOptions::packet_socket
};

/// \brief The settings a camera's owner may change while streaming. Aravis maps each onto the
/// GenICam feature the camera has (ExposureTime or ExposureTimeAbs; Gain or GainRaw).
enum class CameraControl { kExposureUs, kGain };

/// \brief One buffer as the stream delivered it.
struct AravisFrame {
  bool complete = false;       ///< false: Aravis reported the buffer incomplete or failed
  std::uint64_t frame_id = 0;  ///< the camera's block id
  TimestampNs device_ns = 0;   ///< the camera's timestamp, 0 when it has none
  TimestampNs arrival_ns = 0;  ///< daemon clock when the host received it
  cv::Mat image;               ///< Mono8 or BGR8, own copy; empty when !complete
};

class AravisCamera {
 public:
  /// Discovers the cameras, opens the one named and configures it (not yet acquiring).
  /// kNotFound names the id and the cameras that were found.
  static Result<std::unique_ptr<AravisCamera>> open(const AravisRequest& request);
  ~AravisCamera();
  AravisCamera(const AravisCamera&) = delete;
  AravisCamera& operator=(const AravisCamera&) = delete;

  Status start_acquisition();
  /// The next buffer, waiting at most `timeout` (0: only what is already there). kTimeout when none.
  Result<AravisFrame> pop(std::chrono::microseconds timeout);
  /// True when stream packets arrived since the last call (GigE Vision: a frame still being
  /// received or resent is a sign of life before its buffer is done). False where the stream
  /// does not count packets.
  bool packets_arrived();
  /// The camera is known to be gone: the destructor skips the AcquisitionStop it would wait for.
  void mark_lost() { lost_ = true; }

  const std::string& device_id() const { return device_id_; }
  double frame_rate() const { return fps_; }
  int width() const { return width_; }
  int height() const { return height_; }
  /// "Aravis-Fake-GV01 Mono8 640x240 15fps".
  std::string details() const;

  Status set(CameraControl control, double value);
  Result<double> get(CameraControl control) const;

 private:
  struct Handles;
  explicit AravisCamera(std::unique_ptr<Handles> handles);
  Status configure(const AravisRequest& request);

  std::unique_ptr<Handles> h_;
  std::string device_id_;
  std::string pixel_format_name_;
  std::uint32_t pixel_format_ = 0;
  int width_ = 0;
  int height_ = 0;
  double fps_ = 0.0;
  std::uint64_t packets_seen_ = 0;
  bool acquiring_ = false;
  bool lost_ = false;
};

}  // namespace sov::camera
