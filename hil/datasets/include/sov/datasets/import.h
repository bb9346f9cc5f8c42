#pragma once
// \brief Converts public stereo data sets (the folders of ../shared/data) into recordings
// (FORMATS.md) with their ground truth, so the same replay and evaluation run on them.

#include <filesystem>
#include <string>
#include <vector>

#include "sov/common/result.h"

namespace sov::datasets {

enum class Kind { kKitti2015, kKitti2012, kMiddlebury, kKittiOdometry };

struct ImportRequest {
  Kind kind = Kind::kKitti2015;
  std::filesystem::path source;  ///< the data set's folder (for Middlebury: one scene's folder)
  std::string frame;             ///< KITTI stereo: frame id such as "000000"; empty for the others
  std::filesystem::path out;     ///< the recording to create (absent or empty)
  int max_frames = -1;           ///< KITTI odometry: first N frames only
};

/// Writes the recording; the error names the source file that is missing or malformed.
Status import_dataset(const ImportRequest& request);

/// Parses "kitti2015", "kitti2012", "middlebury", "kitti-odometry".
Result<Kind> parse_kind(const std::string& name);

/// The frame ids of a KITTI stereo folder that have ground truth (disp_occ*).
std::vector<std::string> kitti_frames_with_gt(const std::filesystem::path& source, Kind kind);

}  // namespace sov::datasets
