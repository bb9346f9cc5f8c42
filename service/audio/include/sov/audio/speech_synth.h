#pragma once
// \brief Text -> mono samples, off the real-time thread. Backends: espeak-ng (synchronous mode into
// a buffer) and a fake that gives a tone as long as the text would be (tests, builds without voice
// data); make_speech_synth() chooses in one place.

#include <memory>
#include <string>
#include <vector>

#include "sov/common/result.h"

namespace sov::audio {

class SpeechSynth {
 public:
  virtual ~SpeechSynth() = default;
  /// Mono samples in [-1, 1] at sample_rate.
  virtual Result<std::vector<float>> synthesize(const std::string& text, int sample_rate) = 0;
};

/// "espeak" (voice: espeak-ng's default English) or "fake".
Result<std::unique_ptr<SpeechSynth>> make_speech_synth(const std::string& kind);

}  // namespace sov::audio
