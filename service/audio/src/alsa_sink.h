#pragma once
// ALSA playback (S16_LE stereo, interleaved). write() blocks only on the device (it is called by the
// render thread, never by the pipeline); an xrun is counted and recovered with snd_pcm_recover.

#include <alsa/asoundlib.h>

#include <string>
#include <vector>

#include "sov/audio/audio_sink.h"

namespace sov::audio {

class AlsaSink final : public AudioSink {
 public:
  /// Opens the device with a period of period_frames and a buffer of periods * period_frames.
  static Result<std::unique_ptr<AudioSink>> open(const std::string& device, int sample_rate,
                                                 int period_frames = 256, int periods = 3);
  ~AlsaSink() override;
  Status write(const float* interleaved, std::size_t frames) override;
  Status close() override;
  SinkStats stats() const override { return stats_; }

 private:
  AlsaSink(snd_pcm_t* pcm, int sample_rate, std::size_t max_frames)
      : pcm_(pcm), sample_rate_(sample_rate), pcm_buf_(2 * max_frames) {}
  snd_pcm_t* pcm_;
  int sample_rate_;
  std::vector<std::int16_t> pcm_buf_;  ///< sized at open for the largest block: no allocation later
  SinkStats stats_;
};

}  // namespace sov::audio
