#pragma once
// The files a replay writes, kept so that a failed replay leaves nothing half-written that looks valid.

#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "sov/common/atomic_file.h"
#include "sov/common/result.h"
#include "sov/scene/scene_frame.h"

namespace sov::replay {

class ReplayOutputs {
 public:
  ReplayOutputs(std::optional<std::filesystem::path> scene_log,
                std::optional<std::filesystem::path> disparity_dir);
  ~ReplayOutputs();  ///< removes everything written unless commit() succeeded

  Status open();
  Status add_scene(const scene::SceneFrame& frame);
  Status add_disparity(TimestampNs t, const cv::Mat& disparity_f32);
  Status commit();

 private:
  std::optional<std::filesystem::path> disparity_dir_;
  std::unique_ptr<AtomicTextFile> scene_log_;
  std::vector<std::filesystem::path> written_;
  bool created_disparity_dir_ = false;
  bool committed_ = false;
};

}  // namespace sov::replay
