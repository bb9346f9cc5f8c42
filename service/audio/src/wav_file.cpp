#include "sov/audio/wav_file.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

namespace sov::audio {

namespace {

void put_u32(std::ostream& o, std::uint32_t v) {
  const char b[4] = {static_cast<char>(v), static_cast<char>(v >> 8), static_cast<char>(v >> 16),
                     static_cast<char>(v >> 24)};
  o.write(b, 4);
}
void put_u16(std::ostream& o, std::uint16_t v) {
  const char b[2] = {static_cast<char>(v), static_cast<char>(v >> 8)};
  o.write(b, 2);
}
std::uint32_t u32(const unsigned char* p) {
  return p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
std::uint16_t u16(const unsigned char* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}

}  // namespace

WavFileSink::WavFileSink(std::filesystem::path path, int sample_rate)
    : file_(std::move(path)), sample_rate_(sample_rate) {}

Status WavFileSink::open() {
  if (auto s = file_.open(); !s) return s;
  write_header(0);
  return {};
}

void WavFileSink::write_header(std::uint32_t data_bytes) {
  std::ostream& o = file_.stream();
  o.write("RIFF", 4);
  put_u32(o, 36 + data_bytes);
  o.write("WAVEfmt ", 8);
  put_u32(o, 16);
  put_u16(o, 1);  // PCM
  put_u16(o, 2);
  put_u32(o, static_cast<std::uint32_t>(sample_rate_));
  put_u32(o, static_cast<std::uint32_t>(sample_rate_) * 4);
  put_u16(o, 4);
  put_u16(o, 16);
  o.write("data", 4);
  put_u32(o, data_bytes);
}

Status WavFileSink::write(const float* interleaved, std::size_t frames) {
  pcm_.resize(2 * frames);
  for (std::size_t i = 0; i < 2 * frames; ++i) {
    const float v = std::clamp(interleaved[i], -1.f, 1.f);
    pcm_[i] = static_cast<std::int16_t>(std::lround(v * 32767.f));
  }
  // Little-endian host (x86-64, aarch64 Linux): the samples go out as they are.
  file_.stream().write(reinterpret_cast<const char*>(pcm_.data()),
                       static_cast<std::streamsize>(pcm_.size() * sizeof(std::int16_t)));
  stats_.frames_written += frames;
  if (!file_.stream()) return make_error(ErrorCode::kIo, file_.target().string() + ": write failed");
  return {};
}

Status WavFileSink::close() {
  file_.stream().seekp(0);
  write_header(static_cast<std::uint32_t>(stats_.frames_written * 4));
  return file_.commit();
}

Result<WavData> read_wav(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(ErrorCode::kNotFound, path.string() + ": cannot open");
  std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto bad = [&](const char* what) {
    return make_error(ErrorCode::kInvalidInput, path.string() + ": " + what);
  };
  if (b.size() < 12 || std::memcmp(b.data(), "RIFF", 4) != 0 || std::memcmp(b.data() + 8, "WAVE", 4) != 0)
    return bad("not a RIFF WAVE file");
  WavData w;
  int bits = 0;
  std::size_t pos = 12;
  while (pos + 8 <= b.size()) {
    const std::uint32_t size = u32(&b[pos + 4]);
    const std::size_t body = pos + 8;
    if (body + size > b.size()) return bad("chunk runs past the end of the file");
    if (std::memcmp(&b[pos], "fmt ", 4) == 0) {
      if (size < 16 || u16(&b[body]) != 1) return bad("not PCM");
      w.channels = u16(&b[body + 2]);
      w.sample_rate = static_cast<int>(u32(&b[body + 4]));
      bits = u16(&b[body + 14]);
    } else if (std::memcmp(&b[pos], "data", 4) == 0) {
      if (bits != 16 || w.channels <= 0) return bad("data before a 16-bit fmt chunk");
      w.samples.resize(size / 2);
      for (std::size_t i = 0; i < w.samples.size(); ++i) {
        w.samples[i] = static_cast<float>(static_cast<std::int16_t>(u16(&b[body + 2 * i]))) / 32767.f;
      }
      return w;
    }
    pos = body + size + (size & 1);
  }
  return bad("no data chunk");
}

}  // namespace sov::audio
