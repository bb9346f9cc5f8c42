#include "alsa_sink.h"

#include <algorithm>
#include <cmath>

namespace sov::audio {

namespace {
Error alsa_error(const std::string& device, const char* what, int err) {
  return make_error(ErrorCode::kIo, "ALSA " + device + ": " + what + ": " + snd_strerror(err));
}
}  // namespace

Result<std::unique_ptr<AudioSink>> AlsaSink::open(const std::string& device, int sample_rate,
                                                  int period_frames, int periods) {
  snd_pcm_t* pcm = nullptr;
  if (int e = snd_pcm_open(&pcm, device.c_str(), SND_PCM_STREAM_PLAYBACK, 0); e < 0) {
    return make_error(ErrorCode::kNotFound, "ALSA " + device + ": cannot open: " + snd_strerror(e));
  }
  snd_pcm_uframes_t period = static_cast<snd_pcm_uframes_t>(period_frames);
  snd_pcm_uframes_t buffer = period * static_cast<snd_pcm_uframes_t>(periods);
  snd_pcm_hw_params_t* hw = nullptr;
  snd_pcm_hw_params_alloca(&hw);
  unsigned rate = static_cast<unsigned>(sample_rate);
  int e = snd_pcm_hw_params_any(pcm, hw);
  if (e >= 0) e = snd_pcm_hw_params_set_access(pcm, hw, SND_PCM_ACCESS_RW_INTERLEAVED);
  if (e >= 0) e = snd_pcm_hw_params_set_format(pcm, hw, SND_PCM_FORMAT_S16_LE);
  if (e >= 0) e = snd_pcm_hw_params_set_channels(pcm, hw, 2);
  if (e >= 0) e = snd_pcm_hw_params_set_rate_near(pcm, hw, &rate, nullptr);
  if (e >= 0) e = snd_pcm_hw_params_set_period_size_near(pcm, hw, &period, nullptr);
  if (e >= 0) e = snd_pcm_hw_params_set_buffer_size_near(pcm, hw, &buffer);
  if (e >= 0) e = snd_pcm_hw_params(pcm, hw);
  if (e < 0) {
    snd_pcm_close(pcm);
    return alsa_error(device, "cannot set 48 kHz S16 stereo", e);
  }
  if (rate != static_cast<unsigned>(sample_rate)) {
    snd_pcm_close(pcm);
    return make_error(ErrorCode::kUnsupported,
                      "ALSA " + device + ": no " + std::to_string(sample_rate) + " Hz");
  }
  return std::unique_ptr<AudioSink>(new AlsaSink(pcm, sample_rate, std::max<std::size_t>(buffer, 4096)));
}

AlsaSink::~AlsaSink() {
  if (pcm_) snd_pcm_close(pcm_);
}

Status AlsaSink::write(const float* interleaved, std::size_t frames) {
  frames = std::min(frames, pcm_buf_.size() / 2);
  for (std::size_t i = 0; i < 2 * frames; ++i) {
    pcm_buf_[i] = static_cast<std::int16_t>(std::lround(std::clamp(interleaved[i], -1.f, 1.f) * 32767.f));
  }
  std::size_t done = 0;
  while (done < frames) {
    const snd_pcm_sframes_t n = snd_pcm_writei(pcm_, pcm_buf_.data() + 2 * done, frames - done);
    if (n < 0) {
      if (n == -EPIPE) ++stats_.underruns;
      if (int e = snd_pcm_recover(pcm_, static_cast<int>(n), 1); e < 0) {
        return make_error(ErrorCode::kIo, std::string("ALSA write: ") + snd_strerror(e));
      }
      continue;
    }
    done += static_cast<std::size_t>(n);
  }
  stats_.frames_written += frames;
  snd_pcm_sframes_t delay = 0;
  if (snd_pcm_delay(pcm_, &delay) == 0) {
    stats_.device_delay_ms = 1000.0 * static_cast<double>(delay) / sample_rate_;
  }
  return {};
}

Status AlsaSink::close() {
  if (!pcm_) return {};
  snd_pcm_drain(pcm_);
  snd_pcm_close(pcm_);
  pcm_ = nullptr;
  return {};
}

}  // namespace sov::audio
