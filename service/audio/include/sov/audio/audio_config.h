#pragma once
// \brief Everything the audio encoding can be tuned by: modes, sound sets, volumes, the number of
// simultaneous sources, the scanning sphere, the HRTF. Defaults follow the Sound of Vision paper's
// advice to keep few simultaneous sources.

#include <array>
#include <cstddef>
#include <string>

namespace sov::audio {

/// What a source says by its timbre. The order indexes AudioConfig::sound_set.
enum class SoundKind { kObstacle, kWall, kNegative, kDynamic, kHeadHeight, kBeacon, kAlert };
inline constexpr std::size_t kSoundKindCount = 7;

/// \brief One timbre: a fundamental with a few harmonics plus band noise, pulsed.
struct Timbre {
  double base_hz = 440;
  int harmonics = 4;      ///< partials at k * base_hz, amplitude 1/k
  double noise = 0.2;     ///< share of white noise mixed in (gives broadband cues to the HRTF)
  double vibrato_hz = 0;  ///< frequency modulation rate (dynamic objects wobble)
  double alt_hz = 0;      ///< > 0: alternates with this second fundamental (two-tone alerts)
  double gain = 0.5;      ///< linear, before distance
};

enum class EncodingMode { kContinuous, kScanning };

struct AudioConfig {
  int sample_rate = 48000;
  int block_frames = 256;  ///< one render block (5.3 ms at 48 kHz); filters crossfade across one
  std::size_t max_sources = 5;
  EncodingMode mode = EncodingMode::kContinuous;
  double master_gain = 0.5;  ///< one source at 1 m, 70 deg to a side, peaks at 0.45 full scale

  /// Distance -> loudness and pulse rate: near sounds loud and fast, far quiet and slow.
  double near_m = 0.5;
  double far_m = 8.0;
  double near_pulse_hz = 8.0;
  double far_pulse_hz = 1.5;
  double far_gain = 0.15;  ///< loudness at far_m relative to near_m (linear)

  /// Iterative scanning: a sphere grows from the wearer at scan_speed_mps up to scan_range_m, then
  /// starts again; an object sounds for scan_ping_s when the sphere reaches its distance.
  double scan_speed_mps = 4.0;
  double scan_range_m = 8.0;
  double scan_ping_s = 0.12;

  /// The best free direction as a beacon: continuously, or only while requested.
  bool beacon_continuous = false;
  double beacon_pulse_hz = 2.0;

  /// Alerts (negative obstacles, head-height objects) pre-empt everything: other sources are
  /// silenced while one sounds, within alert_max_distance_m.
  double alert_max_distance_m = 3.0;

  /// Spoken prompts duck the scene sounds to this gain.
  double prompt_duck_gain = 0.3;
  double prompt_gain = 0.9;

  /// HRTF: a SOFA file (empty: the MIT KEMAR set Debian's libmysofa1 ships) cut to hrir_taps at
  /// sample_rate (KEMAR's energy lies in its first ~4 ms; 256 taps = 5.3 ms keep the ITD and ILD).
  std::string sofa_path;
  int hrir_taps = 256;

  std::array<Timbre, kSoundKindCount> sound_set{{
      {440, 5, 0.25, 0, 0, 0.5},     // obstacle: a warm buzz
      {220, 3, 0.6, 0, 0, 0.45},     // wall: low and noisy
      {330, 6, 0.1, 0, 0, 0.6},      // negative (hole, stairs down)
      {520, 4, 0.2, 6.0, 0, 0.5},    // dynamic: vibrato
      {1100, 3, 0.15, 0, 0, 0.55},   // head height: high
      {880, 2, 0.05, 0, 0, 0.4},     // free-direction beacon: soft tick
      {1000, 3, 0.2, 0, 1400, 0.9},  // alert: two-tone
  }};
};

/// The default SOFA file: MIT KEMAR (normal pinna), from Debian's libmysofa1.
inline constexpr const char* kDefaultSofaPath = "/usr/share/libmysofa/MIT_KEMAR_normal_pinna.sofa";

}  // namespace sov::audio
