#pragma once
// A structural check of a PNG file without decoding it: signature, IHDR and a final IEND chunk.
// Catches missing, truncated and foreign files before a replay starts.

#include <filesystem>

#include "sov/common/result.h"

namespace sov::recording::detail {

struct PngInfo {
  int width = 0;
  int height = 0;
  int bit_depth = 0;
  int color_type = 0;  ///< 0 grey, 2 RGB, 3 palette, 4 grey+alpha, 6 RGBA
};

Result<PngInfo> check_png(const std::filesystem::path& file);

}  // namespace sov::recording::detail
