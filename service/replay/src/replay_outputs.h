#pragma once
// The files a replay writes, kept so that a failed replay leaves nothing half-written that looks valid:
// text outputs are renamed into place at commit(); image folders are removed again (with what was
// written into them) when the replay fails.

#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "belt_log_output.h"
#include "sov/audio/scene_wav_writer.h"
#include "sov/common/atomic_file.h"
#include "sov/common/result.h"
#include "sov/scene/scene_frame.h"

namespace sov::replay {

/// \brief A folder of one PNG a frame, `<t>.png`.
class FrameImageDir {
 public:
  explicit FrameImageDir(std::filesystem::path dir) : dir_(std::move(dir)) {}
  ~FrameImageDir();  ///< removes what was written (and the folder if it made it) unless kept

  Status open();
  Status add(TimestampNs t, const cv::Mat& image);
  void keep() { kept_ = true; }

 private:
  std::filesystem::path dir_;
  std::vector<std::filesystem::path> written_;
  bool created_ = false;
  bool kept_ = false;
};

struct ReplayOutputPaths {
  std::optional<std::filesystem::path> scene_log;
  std::optional<std::filesystem::path> disparity_dir;
  std::optional<std::filesystem::path> fused_depth_dir;
  std::optional<std::filesystem::path> trajectory;
  std::optional<std::filesystem::path> labels_dir;
  std::optional<std::filesystem::path> belt_log;
  std::optional<std::filesystem::path> audio_wav;
};

class ReplayOutputs {
 public:
  explicit ReplayOutputs(const ReplayOutputPaths& paths);

  Status open();
  /// The scene log's line and the belt frames the scene causes.
  Status add_scene(const scene::SceneFrame& frame);
  /// Disparity in pixels (CV_32F); empty: the stage did not run this frame, nothing is written.
  Status add_disparity(TimestampNs t, const cv::Mat& disparity_f32);
  /// Fused depth in metres (CV_32F); empty: nothing is written, as for the disparity.
  Status add_fused_depth(TimestampNs t, const cv::Mat& depth_m);
  Status add_pose(TimestampNs t, const Eigen::Isometry3d& T_world_cam0);
  /// Scene labels (CV_16U, sov/scene/labels.h); empty: nothing is written.
  Status add_labels(TimestampNs t, const cv::Mat& labels_u16);
  Status commit();

 private:
  std::unique_ptr<AtomicTextFile> scene_log_;
  std::unique_ptr<AtomicTextFile> trajectory_;
  std::unique_ptr<BeltLogOutput> belt_log_;
  std::unique_ptr<FrameImageDir> disparity_;
  std::unique_ptr<FrameImageDir> fused_depth_;
  std::unique_ptr<FrameImageDir> labels_;
  std::optional<std::filesystem::path> audio_wav_path_;
  std::unique_ptr<audio::SceneWavWriter> audio_wav_;
};

/// uint16 PNG encoding of a depth map (FORMATS.md): millimetres, rounded, 0 where there is none or
/// beyond 65.535 m.
cv::Mat encode_depth_mm_u16(const cv::Mat& depth_m);

}  // namespace sov::replay
