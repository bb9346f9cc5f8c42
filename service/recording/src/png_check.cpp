#include "png_check.h"

#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>

namespace sov::recording::detail {
namespace {

std::uint32_t be32(const unsigned char* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) | p[3];
}

}  // namespace

Result<PngInfo> check_png(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return make_error(ErrorCode::kNotFound, file.string() + ": missing or unreadable image");
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::array<unsigned char, 33> head{};  // signature + IHDR chunk (4 len, 4 type, 13 data, 4 crc)
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  if (in.gcount() != static_cast<std::streamsize>(head.size()) ||
      std::memcmp(head.data(), kSignature, 8) != 0) {
    return make_error(ErrorCode::kInvalidInput, file.string() + ": not a PNG image");
  }
  if (be32(&head[8]) != 13 || std::memcmp(&head[12], "IHDR", 4) != 0) {
    return make_error(ErrorCode::kInvalidInput, file.string() + ": PNG without IHDR header");
  }
  PngInfo info;
  info.width = static_cast<int>(be32(&head[16]));
  info.height = static_cast<int>(be32(&head[20]));
  info.bit_depth = head[24];
  info.color_type = head[25];
  // The last 12 bytes of a complete PNG are the IEND chunk: length 0, "IEND", CRC AE 42 60 82.
  static constexpr unsigned char kIend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  in.seekg(-12, std::ios::end);
  std::array<unsigned char, 12> tail{};
  in.read(reinterpret_cast<char*>(tail.data()), tail.size());
  if (in.gcount() != 12 || std::memcmp(tail.data(), kIend, 12) != 0) {
    return make_error(ErrorCode::kInvalidInput, file.string() + ": truncated PNG (no IEND chunk at the end)");
  }
  return info;
}

}  // namespace sov::recording::detail
