#include "sov/audio/hrtf.h"

#include <mysofa.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace sov::audio {

namespace {
constexpr double kDegPerRad = 180.0 / M_PI;
}

Direction direction_of(const double p_cam[3]) {
  const double x = p_cam[0], y = p_cam[1], z = p_cam[2];
  return {std::atan2(x, z) * kDegPerRad, std::atan2(-y, std::hypot(x, z)) * kDegPerRad};
}

Result<std::unique_ptr<HrtfSet>> HrtfSet::open(const std::string& sofa_path, int sample_rate, int taps) {
  if (taps <= 0 || taps > kMaxHrirTaps) {
    return make_error(ErrorCode::kInvalidInput,
                      "hrir_taps " + std::to_string(taps) + " outside 1.." + std::to_string(kMaxHrirTaps));
  }
  int file_taps = 0;
  int err = 0;
  MYSOFA_EASY* easy = mysofa_open(sofa_path.c_str(), static_cast<float>(sample_rate), &file_taps, &err);
  if (!easy) {
    return make_error(
        err == MYSOFA_READ_ERROR ? ErrorCode::kNotFound : ErrorCode::kInvalidInput,
        "cannot open SOFA file " + sofa_path + " (libmysofa error " + std::to_string(err) + ")");
  }
  return std::unique_ptr<HrtfSet>(new HrtfSet(easy, file_taps, std::min(taps, file_taps), sample_rate));
}

HrtfSet::~HrtfSet() {
  mysofa_close(easy_);
}

void HrtfSet::filter(Direction d, HrirPair& out) const {
  // SOFA's frame: x forward, y left, z up.
  const double az = d.azimuth_deg / kDegPerRad, el = d.elevation_deg / kDegPerRad;
  const float x = static_cast<float>(std::cos(el) * std::cos(az));
  const float y = static_cast<float>(-std::cos(el) * std::sin(az));
  const float z = static_cast<float>(std::sin(el));
  thread_local std::vector<float> l, r;
  l.assign(static_cast<std::size_t>(file_taps_), 0.f);
  r.assign(static_cast<std::size_t>(file_taps_), 0.f);
  float delay_l = 0, delay_r = 0;  // seconds; KEMAR's are 0 (the ITD is in the responses)
  mysofa_getfilter_float(easy_, x, y, z, l.data(), r.data(), &delay_l, &delay_r);
  out.taps = taps_;
  out.left.fill(0.f);
  out.right.fill(0.f);
  const auto put = [&](const std::vector<float>& ir, float delay_s, std::array<float, kMaxHrirTaps>& dst) {
    const int shift = static_cast<int>(std::lround(delay_s * static_cast<float>(sample_rate_)));
    for (int i = 0; i + shift < taps_ && i < file_taps_; ++i) {
      if (i + shift >= 0) dst[static_cast<std::size_t>(i + shift)] = ir[static_cast<std::size_t>(i)];
    }
  };
  put(l, delay_l, out.left);
  put(r, delay_r, out.right);
}

}  // namespace sov::audio
