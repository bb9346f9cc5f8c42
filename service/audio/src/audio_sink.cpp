#include "sov/audio/audio_sink.h"

#include "alsa_sink.h"
#include "sov/audio/wav_file.h"

namespace sov::audio {

namespace {

/// The fake: counts what it is given.
class NullSink final : public AudioSink {
 public:
  Status write(const float*, std::size_t frames) override {
    stats_.frames_written += frames;
    return {};
  }
  Status close() override { return {}; }
  SinkStats stats() const override { return stats_; }

 private:
  SinkStats stats_;
};

}  // namespace

Result<std::unique_ptr<AudioSink>> make_audio_sink(const std::string& spec, int sample_rate) {
  if (spec == "null") return std::unique_ptr<AudioSink>(new NullSink());
  if (spec.rfind("wav:", 0) == 0) {
    auto sink = std::make_unique<WavFileSink>(spec.substr(4), sample_rate);
    if (auto s = sink->open(); !s) return s.error();
    return std::unique_ptr<AudioSink>(std::move(sink));
  }
  if (spec.rfind("alsa:", 0) == 0) return AlsaSink::open(spec.substr(5), sample_rate);
  return make_error(ErrorCode::kInvalidInput,
                    "unknown audio sink \"" + spec + "\" (wav:FILE, alsa:DEVICE, null)");
}

}  // namespace sov::audio
