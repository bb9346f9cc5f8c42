#pragma once
// \brief The Aravis backend of CameraSource: GenICam cameras (GigE Vision, USB3 Vision), either one
// stereo camera delivering both images side by side in one frame, or two synchronised cameras
// whose frames are paired by timestamp. Exposure and gain control, a pool of stream buffers, a
// deadline on every wait, and recovery (close and reopen with backoff) driven from next().

#include <chrono>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "sov/camera/camera_source.h"
#include "sov/camera/factory.h"
#include "sov/common/result.h"

namespace sov::camera {

/// \brief What an AravisSource opens and how it behaves.
struct AravisOptions {
  /// Empty: the first camera found; one: a side-by-side stereo camera; two: the left and right
  /// cameras of a pair. An id is an Aravis device id ("Basler-21234567"), a serial number or an
  /// IP address; ids starting with "Fake_" open Aravis's in-process fake camera (tests, demos).
  std::vector<std::string> device_ids;
  CameraSettings settings;  ///< width and height of one image, frame rate
  int buffer_count = 8;     ///< stream buffers per camera
  /// GigE Vision cameras: receive the stream through a packet socket (an AF_PACKET ring, Aravis's
  /// fast path where the process may open one) or, false, a plain UDP socket. qemu-user does not
  /// emulate the packet ring (the stream receives nothing), so the emulated aarch64 tests use false.
  bool packet_socket = true;
  /// A pair is two frames whose mapped timestamps differ by at most this many frame periods.
  double pair_tolerance_periods = 0.25;
  /// A camera not heard at all (no buffer, no stream packet) for this many frame periods is
  /// stalled (unplugged, powered off, cable cut).
  double stall_periods = 2.0;
  /// So is one that gives no whole frame (or pair) for this long: only incomplete buffers (a
  /// link losing packets), or, just started, nothing yet (cameras take a while for the first).
  std::chrono::milliseconds whole_frame_grace{1000};
  std::chrono::milliseconds backoff_min{100};   ///< reopen delay after the first failed reopen
  std::chrono::milliseconds backoff_max{2000};  ///< the delay doubles up to this
};

/// \brief Parses the part of an "aravis[:ID[,ID2]]" spec after the colon ("" for plain
/// "aravis"). More than two ids or an empty id is kInvalidInput.
Result<AravisOptions> parse_aravis_spec(std::string_view ids, const CameraSettings& settings);

/// \brief A GenICam stereo camera (or pair) through Aravis.
///
/// All Aravis calls on the open cameras are made on the thread that calls next() (and the
/// exposure and gain calls, which must come from that thread too). Opening and closing, which
/// Aravis does with blocking discovery and register writes of several seconds when a camera is
/// gone, run as one background job at a time that next() only waits for within its timeout.
class AravisSource final : public CameraSource {
 public:
  explicit AravisSource(AravisOptions options);
  ~AravisSource() override;

  /// Opens (blocking until the open succeeds or fails); on failure next() keeps retrying.
  Status start() override;
  void stop() override;
  /// kTimeout while no pair arrived in time, and also while stalled, recovering or reopening
  /// (the message says which); never kNotFound, since a camera has no end.
  Result<CapturedPair> next(std::chrono::milliseconds timeout) override;
  double frame_rate() const override;
  device::DeviceStatus status() const override;

  /// Exposure time in microseconds (GenICam ExposureTime or ExposureTimeAbs, whichever the
  /// camera has), applied to every camera and again after each reopen.
  Status set_exposure_us(double exposure_us);
  Result<double> exposure_us() const;
  /// Gain (GenICam Gain, or GainRaw), applied like the exposure.
  Status set_gain(double gain);
  Result<double> gain() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// \brief make_camera_source()'s line for the "aravis" scheme.
Result<std::unique_ptr<CameraSource>> make_aravis_source(std::string_view ids,
                                                         const CameraSettings& settings);

}  // namespace sov::camera
