#include "replay_outputs.h"

#include "sov/recording/recording.h"

#include "sov/pipeline/disparity_stage.h"

namespace sov::replay {
namespace fs = std::filesystem;

ReplayOutputs::ReplayOutputs(std::optional<fs::path> scene_log, std::optional<fs::path> disparity_dir)
    : disparity_dir_(std::move(disparity_dir)) {
  if (scene_log) scene_log_ = std::make_unique<AtomicTextFile>(*scene_log);
}

ReplayOutputs::~ReplayOutputs() {
  if (committed_) return;
  std::error_code ec;
  for (const fs::path& p : written_) fs::remove(p, ec);
  if (created_disparity_dir_) fs::remove(*disparity_dir_, ec);  // only succeeds when empty
}

Status ReplayOutputs::open() {
  if (scene_log_) {
    if (auto s = scene_log_->open(); !s) return s;
  }
  if (disparity_dir_) {
    std::error_code ec;
    if (!fs::exists(*disparity_dir_, ec)) created_disparity_dir_ = true;
    fs::create_directories(*disparity_dir_, ec);
    if (ec) return make_error(ErrorCode::kIo, disparity_dir_->string() + ": " + ec.message());
  }
  return {};
}

Status ReplayOutputs::add_scene(const scene::SceneFrame& frame) {
  if (!scene_log_) return {};
  scene_log_->stream() << scene::to_json_line(frame) << '\n';
  if (!scene_log_->stream())
    return make_error(ErrorCode::kIo, scene_log_->target().string() + ": write failed");
  return {};
}

Status ReplayOutputs::add_disparity(TimestampNs t, const cv::Mat& disparity_f32) {
  if (!disparity_dir_) return {};
  const fs::path file = *disparity_dir_ / (std::to_string(t) + ".png");
  if (disparity_f32.empty()) return {};  // no disparity this frame (a stage failed): nothing to write
  if (auto s = recording::write_png_atomically(file, pipeline::encode_disparity_u16(disparity_f32)); !s)
    return s;
  written_.push_back(file);
  return {};
}

Status ReplayOutputs::commit() {
  if (scene_log_) {
    if (auto s = scene_log_->commit(); !s) return s;
  }
  committed_ = true;
  return {};
}

}  // namespace sov::replay
