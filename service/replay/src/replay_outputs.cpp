#include "replay_outputs.h"

#include "sov/pipeline/disparity_stage.h"
#include "sov/recording/recording.h"
#include "sov/recording/tum_trajectory.h"

namespace sov::replay {
namespace fs = std::filesystem;

FrameImageDir::~FrameImageDir() {
  if (kept_) return;
  std::error_code ec;
  for (const fs::path& p : written_) fs::remove(p, ec);
  if (created_) fs::remove(dir_, ec);  // only succeeds when empty
}

Status FrameImageDir::open() {
  std::error_code ec;
  if (!fs::exists(dir_, ec)) created_ = true;
  fs::create_directories(dir_, ec);
  if (ec) return make_error(ErrorCode::kIo, dir_.string() + ": " + ec.message());
  return {};
}

Status FrameImageDir::add(TimestampNs t, const cv::Mat& image) {
  const fs::path file = dir_ / (std::to_string(t) + ".png");
  if (auto s = recording::write_png_atomically(file, image); !s) return s;
  written_.push_back(file);
  return {};
}

ReplayOutputs::ReplayOutputs(const ReplayOutputPaths& paths) {
  if (paths.scene_log) scene_log_ = std::make_unique<AtomicTextFile>(*paths.scene_log);
  if (paths.trajectory) trajectory_ = std::make_unique<AtomicTextFile>(*paths.trajectory);
  if (paths.belt_log) belt_log_ = std::make_unique<BeltLogOutput>(*paths.belt_log);
  if (paths.disparity_dir) disparity_ = std::make_unique<FrameImageDir>(*paths.disparity_dir);
  if (paths.fused_depth_dir) fused_depth_ = std::make_unique<FrameImageDir>(*paths.fused_depth_dir);
  if (paths.labels_dir) labels_ = std::make_unique<FrameImageDir>(*paths.labels_dir);
  audio_wav_path_ = paths.audio_wav;
}

Status ReplayOutputs::open() {
  for (AtomicTextFile* f : {scene_log_.get(), trajectory_.get()}) {
    if (!f) continue;
    if (auto s = f->open(); !s) return s;
  }
  if (belt_log_) {
    if (auto s = belt_log_->open(); !s) return s;
  }
  for (FrameImageDir* d : {disparity_.get(), fused_depth_.get(), labels_.get()}) {
    if (!d) continue;
    if (auto s = d->open(); !s) return s;
  }
  if (audio_wav_path_) {
    auto w = audio::SceneWavWriter::open(*audio_wav_path_);
    if (!w) return w.error();
    audio_wav_ = std::move(*w);
  }
  return {};
}

namespace {

Status write_line(AtomicTextFile& file, const std::string& line) {
  file.stream() << line << '\n';
  if (!file.stream()) return make_error(ErrorCode::kIo, file.target().string() + ": write failed");
  return {};
}

}  // namespace

Status ReplayOutputs::add_scene(const scene::SceneFrame& frame) {
  if (belt_log_) {
    if (auto s = belt_log_->add_scene(frame); !s) return s;
  }
  if (audio_wav_) {
    if (auto s = audio_wav_->add(frame); !s) return s;
  }
  if (!scene_log_) return {};
  return write_line(*scene_log_, scene::to_json_line(frame));
}

Status ReplayOutputs::add_disparity(TimestampNs t, const cv::Mat& disparity_f32) {
  if (!disparity_ || disparity_f32.empty()) return {};
  return disparity_->add(t, pipeline::encode_disparity_u16(disparity_f32));
}

Status ReplayOutputs::add_fused_depth(TimestampNs t, const cv::Mat& depth_m) {
  if (!fused_depth_ || depth_m.empty()) return {};
  return fused_depth_->add(t, encode_depth_mm_u16(depth_m));
}

Status ReplayOutputs::add_pose(TimestampNs t, const Eigen::Isometry3d& T_world_cam0) {
  if (!trajectory_) return {};
  return write_line(*trajectory_, recording::format_tum_line({t, T_world_cam0}));
}

Status ReplayOutputs::add_labels(TimestampNs t, const cv::Mat& labels_u16) {
  if (!labels_ || labels_u16.empty()) return {};
  return labels_->add(t, labels_u16);
}

Status ReplayOutputs::commit() {
  for (AtomicTextFile* f : {scene_log_.get(), trajectory_.get()}) {
    if (!f) continue;
    if (auto s = f->commit(); !s) return s;
  }
  if (belt_log_) {
    if (auto s = belt_log_->commit(); !s) return s;
  }
  if (audio_wav_) {
    if (auto s = audio_wav_->commit(); !s) return s;
  }
  for (FrameImageDir* d : {disparity_.get(), fused_depth_.get(), labels_.get()}) {
    if (d) d->keep();
  }
  return {};
}

cv::Mat encode_depth_mm_u16(const cv::Mat& depth_m) {
  cv::Mat mm;
  depth_m.convertTo(mm, CV_32F, 1000.0);
  // Beyond the uint16 range is "none", not a clipped 65.535 m that would look like a measurement.
  cv::Mat too_far = mm > 65535.0;
  mm.setTo(0.0, too_far);
  cv::Mat out;
  mm.convertTo(out, CV_16U);  // rounds; <= 0 saturates to 0
  return out;
}

}  // namespace sov::replay
