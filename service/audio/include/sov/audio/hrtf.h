#pragma once
// \brief Measured head-related impulse responses from a SOFA file (libmysofa), at the render rate,
// interpolated between the measured directions.

#include <array>
#include <memory>
#include <string>

#include "sov/common/result.h"

struct MYSOFA_EASY;

namespace sov::audio {

inline constexpr int kMaxHrirTaps = 512;

/// \brief The left and right impulse responses of one direction, `taps` long (delays folded in).
struct HrirPair {
  int taps = 0;
  std::array<float, kMaxHrirTaps> left{};
  std::array<float, kMaxHrirTaps> right{};
};

/// \brief Direction in the wearer's frame: azimuth degrees, + right; elevation degrees, + up.
struct Direction {
  double azimuth_deg = 0;
  double elevation_deg = 0;
};

/// Direction of a camera-frame point (x right, y down, z forward).
Direction direction_of(const double p_cam[3]);

class HrtfSet {
 public:
  /// Opens a SOFA file and resamples it to sample_rate (libmysofa does when the file's differs);
  /// the responses are cut to `taps` (<= kMaxHrirTaps).
  static Result<std::unique_ptr<HrtfSet>> open(const std::string& sofa_path, int sample_rate, int taps);
  ~HrtfSet();
  HrtfSet(const HrtfSet&) = delete;
  HrtfSet& operator=(const HrtfSet&) = delete;

  /// Interpolated responses for a direction. Not for the real-time thread (libmysofa's lookup).
  void filter(Direction d, HrirPair& out) const;
  int taps() const { return taps_; }
  int file_taps() const { return file_taps_; }

 private:
  HrtfSet(MYSOFA_EASY* easy, int file_taps, int taps, int sample_rate)
      : easy_(easy), file_taps_(file_taps), taps_(taps), sample_rate_(sample_rate) {}
  MYSOFA_EASY* easy_;
  int file_taps_;
  int taps_;
  int sample_rate_;
};

}  // namespace sov::audio
