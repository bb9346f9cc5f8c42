#pragma once
// \brief Where rendered audio goes: interleaved stereo float blocks. Backends: a WAV file, ALSA,
// and a null sink for tests; make_audio_sink() chooses among them in one place.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "sov/common/result.h"

namespace sov::audio {

struct SinkStats {
  std::uint64_t frames_written = 0;
  std::uint64_t underruns = 0;  ///< ALSA xruns recovered
  double device_delay_ms = 0;   ///< frames queued in the device when last written, as time
};

class AudioSink {
 public:
  virtual ~AudioSink() = default;
  /// Blocks of interleaved stereo floats in [-1, 1].
  virtual Status write(const float* interleaved, std::size_t frames) = 0;
  /// Finishes the output (a WAV file appears complete only here).
  virtual Status close() = 0;
  virtual SinkStats stats() const = 0;
};

/// "wav:FILE", "alsa:DEVICE" (e.g. alsa:default, alsa:null) or "null".
Result<std::unique_ptr<AudioSink>> make_audio_sink(const std::string& spec, int sample_rate);

}  // namespace sov::audio
