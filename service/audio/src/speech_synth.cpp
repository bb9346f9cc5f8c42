#include "sov/audio/speech_synth.h"

#include <espeak-ng/speak_lib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>

namespace sov::audio {

namespace {

/// Linear-interpolation resampling (speech only; espeak-ng gives 22.05 kHz).
std::vector<float> resample(const std::vector<float>& in, int from, int to) {
  if (from == to || in.empty()) return in;
  const std::size_t n = in.size() * static_cast<std::size_t>(to) / static_cast<std::size_t>(from);
  std::vector<float> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i) * from / to;
    const auto k = static_cast<std::size_t>(x);
    const float f = static_cast<float>(x - static_cast<double>(k));
    const float a = in[k];
    const float b = k + 1 < in.size() ? in[k + 1] : a;
    out[i] = a + f * (b - a);
  }
  return out;
}

class EspeakSynth final : public SpeechSynth {
 public:
  static Result<std::unique_ptr<SpeechSynth>> create() {
    // espeak-ng keeps global state: one initialisation for the process.
    static std::once_flag once;
    static int rate = -1;
    std::call_once(once, [] { rate = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr, 0); });
    if (rate <= 0)
      return make_error(ErrorCode::kNotFound, "espeak-ng: cannot initialise (voice data missing?)");
    return std::unique_ptr<SpeechSynth>(new EspeakSynth(rate));
  }

  Result<std::vector<float>> synthesize(const std::string& text, int sample_rate) override {
    static std::mutex mutex;  // espeak-ng is not reentrant; never on the real-time thread
    std::lock_guard<std::mutex> lock(mutex);
    std::vector<float> mono;
    espeak_SetSynthCallback(&EspeakSynth::on_samples);
    const espeak_ERROR e =
        espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8, nullptr, &mono);
    if (e != EE_OK) return make_error(ErrorCode::kIo, "espeak-ng: synthesis failed for \"" + text + "\"");
    if (espeak_Synchronize() != EE_OK) return make_error(ErrorCode::kIo, "espeak-ng: synchronise failed");
    return resample(mono, rate_, sample_rate);
  }

 private:
  explicit EspeakSynth(int rate) : rate_(rate) {}
  static int on_samples(short* wav, int n, espeak_EVENT* events) {
    if (!wav || !events) return 0;
    auto* out = static_cast<std::vector<float>*>(events->user_data);
    for (int i = 0; i < n; ++i) out->push_back(static_cast<float>(wav[i]) / 32768.f);
    return 0;
  }
  int rate_;
};

class FakeSynth final : public SpeechSynth {
 public:
  Result<std::vector<float>> synthesize(const std::string& text, int sample_rate) override {
    // ~70 ms a character, a 500 Hz tone with 5 ms ramps.
    const std::size_t n = text.size() * static_cast<std::size_t>(sample_rate) * 7 / 100;
    const std::size_t ramp = static_cast<std::size_t>(sample_rate) / 200;
    std::vector<float> out(n);
    for (std::size_t i = 0; i < n; ++i) {
      const float edge =
          static_cast<float>(std::min(std::min(i, n - 1 - i), ramp)) / static_cast<float>(ramp);
      out[i] = 0.5f * edge *
               static_cast<float>(std::sin(2.0 * M_PI * 500.0 * static_cast<double>(i) / sample_rate));
    }
    return out;
  }
};

}  // namespace

Result<std::unique_ptr<SpeechSynth>> make_speech_synth(const std::string& kind) {
  if (kind == "espeak") return EspeakSynth::create();
  if (kind == "fake") return std::unique_ptr<SpeechSynth>(new FakeSynth());
  return make_error(ErrorCode::kInvalidInput, "unknown speech synthesiser \"" + kind + "\" (espeak, fake)");
}

}  // namespace sov::audio
