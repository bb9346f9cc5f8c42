# Spatial audio: scene -> sources -> HRIR-convolved voices -> a sink (WAV, ALSA, null); prompts.
sov_add_component(sov_audio
  SOURCES src/hrtf.cpp src/scene_encoder.cpp src/voice.cpp src/scene_renderer.cpp
          src/audio_engine.cpp src/scene_audio_track.cpp src/wav_file.cpp src/audio_sink.cpp
          src/alsa_sink.cpp src/speech_synth.cpp src/prompt_player.cpp src/render_thread.cpp
          src/scene_wav_writer.cpp
  PUBLIC_DEPS sov_scene sov_common
  PRIVATE_DEPS PkgConfig::MySofa PkgConfig::EspeakNg PkgConfig::Alsa Threads::Threads)
