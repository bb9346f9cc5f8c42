#pragma once
// \brief 16-bit PCM WAV files: the sink `sovd replay --audio-wav` writes, and a reader for tests
// and evaluation tools.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "sov/audio/audio_sink.h"
#include "sov/common/atomic_file.h"
#include "sov/common/result.h"

namespace sov::audio {

/// \brief Writes stereo 16-bit PCM; the file appears under its name only at close().
class WavFileSink final : public AudioSink {
 public:
  WavFileSink(std::filesystem::path path, int sample_rate);
  Status open();
  Status write(const float* interleaved, std::size_t frames) override;
  Status close() override;
  SinkStats stats() const override { return stats_; }

 private:
  void write_header(std::uint32_t data_bytes);
  AtomicTextFile file_;
  int sample_rate_;
  SinkStats stats_;
  std::vector<std::int16_t> pcm_;
};

struct WavData {
  int sample_rate = 0;
  int channels = 0;
  std::vector<float> samples;  ///< interleaved, [-1, 1]
  std::size_t frames() const { return channels ? samples.size() / static_cast<std::size_t>(channels) : 0; }
};

/// Reads a 16-bit PCM WAV; the error names the file and what is wrong.
Result<WavData> read_wav(const std::filesystem::path& path);

}  // namespace sov::audio
