// sov-audio-render: a scene log (FORMATS.md; also a recording's gt/objects.jsonl, the exact scene)
// rendered to the 48 kHz stereo WAV that `sovd replay --audio-wav` writes, with the encoding chosen
// on the command line: to listen to a scene, or to compare encodings on the same scenes.

#include <fstream>
#include <iostream>
#include <string>

#include "sov/audio/scene_wav_writer.h"
#include "sov/common/cli.h"
#include "sov/scene/scene_frame.h"

int main(int argc, char** argv) {
  sov::cli::Parser p("sov-audio-render", "SCENE_LOG --out FILE [options]",
                     "Renders every scene frame of SCENE_LOG to a WAV, sample-accurate with its timestamps.");
  p.set_positionals("SCENE_LOG (JSON Lines, one scene frame a line)", 1, 1);
  p.add_option("--out", "FILE", "the WAV to write");
  p.add_option("--mode", "MODE", "continuous (default) or scanning");
  p.add_option("--max-sources", "N", "simultaneous sources (default 5)");
  p.add_option("--scan-speed", "M_PER_S", "scanning sphere speed (default 4)");
  p.add_switch("--beacon", "sound the best free direction continuously");
  if (auto code = p.parse_or_exit_code(argc, argv)) return *code;
  const auto out = p.value("--out");
  if (!out) {
    std::cerr << "sov-audio-render: --out FILE is required\n";
    return sov::cli::kUsageExit;
  }
  sov::audio::AudioConfig config;
  const std::string mode = p.value("--mode").value_or("continuous");
  if (mode == "scanning") {
    config.mode = sov::audio::EncodingMode::kScanning;
  } else if (mode != "continuous") {
    std::cerr << "sov-audio-render: --mode is continuous or scanning, not " << mode << "\n";
    return sov::cli::kUsageExit;
  }
  auto max_sources = p.int_value("--max-sources", 1, 9);
  auto speed = p.double_value("--scan-speed", 0.1, 100.0);
  if (!max_sources || !speed) {
    std::cerr << (max_sources ? speed.error().message : max_sources.error().message) << "\n";
    return sov::cli::kUsageExit;
  }
  if (*max_sources) config.max_sources = static_cast<std::size_t>(**max_sources);
  if (*speed) config.scan_speed_mps = **speed;
  config.beacon_continuous = p.has("--beacon");

  const std::string log = p.positionals()[0];
  std::ifstream in(log);
  if (!in) {
    std::cerr << "sov-audio-render: cannot open " << log << "\n";
    return sov::cli::kUsageExit;
  }
  auto writer = sov::audio::SceneWavWriter::open(*out, config);
  if (!writer) {
    std::cerr << "sov-audio-render: " << writer.error().message << "\n";
    return 1;
  }
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    auto frame = sov::scene::parse_scene_frame(line);
    if (!frame) {
      std::cerr << "sov-audio-render: " << log << ":" << n << ": " << frame.error().message << "\n";
      return sov::cli::kUsageExit;
    }
    if (auto s = (*writer)->add(*frame); !s) {
      std::cerr << "sov-audio-render: " << s.error().message << "\n";
      return 1;
    }
  }
  if (auto s = (*writer)->commit(); !s) {
    std::cerr << "sov-audio-render: " << s.error().message << "\n";
    return 1;
  }
  return 0;
}
