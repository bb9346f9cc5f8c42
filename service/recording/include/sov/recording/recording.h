#pragma once
// \brief Recordings (FORMATS.md): a folder in the EuRoC/ASL layout with calib.yaml, cam0/, cam1/,
// an optional imu0/ and optional ground truth in gt/. The reader validates the whole index when it
// opens, so a replay fails before it writes anything; images are decoded on demand.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sov/common/result.h"
#include "sov/common/time.h"
#include "sov/recording/calibration.h"

namespace sov::recording {

/// \brief One stereo frame of the index: its timestamp and the two image files.
struct FrameEntry {
  TimestampNs t = 0;
  std::filesystem::path cam0;
  std::filesystem::path cam1;
};

/// \brief One IMU sample in the IMU's own frame: gyro rad/s, accelerometer m/s^2 (with gravity).
struct ImuSample {
  TimestampNs t = 0;
  cv::Vec3d gyro;
  cv::Vec3d accel;
};

/// \brief A pose T_world_cam0: position and unit quaternion (w, x, y, z).
struct PoseSample {
  TimestampNs t = 0;
  cv::Vec3d p;
  cv::Vec4d q_wxyz{1, 0, 0, 0};
};

/// \brief The two decoded images of a frame, 8-bit grey or BGR, at the calibrated size.
struct StereoImages {
  TimestampNs t = 0;
  cv::Mat left;
  cv::Mat right;
};

/// \brief Hands out a time-ordered IMU stream frame by frame: the samples of (after, upto], as the
/// daemon's IMU thread delivers them to the pipeline. Calls must come with increasing times.
class ImuSlicer {
 public:
  explicit ImuSlicer(const std::vector<ImuSample>& imu) : imu_(imu) {}
  std::vector<ImuSample> next(TimestampNs after, TimestampNs upto) {
    std::vector<ImuSample> out;
    while (next_ < imu_.size() && imu_[next_].t <= after) ++next_;
    while (next_ < imu_.size() && imu_[next_].t <= upto) out.push_back(imu_[next_++]);
    return out;
  }

 private:
  const std::vector<ImuSample>& imu_;
  std::size_t next_ = 0;
};

/// \brief Reads a recording folder.
class RecordingReader {
 public:
  /// Opens and validates calib.yaml, the camera indexes (sorted, unique, cam0 = cam1), every image
  /// file's presence and PNG structure and size, imu0 and gt indexes. The error names file and line.
  static Result<RecordingReader> open(const std::filesystem::path& dir);

  const std::filesystem::path& dir() const { return dir_; }
  const StereoCalibration& calibration() const { return calib_; }
  std::size_t frame_count() const { return frames_.size(); }
  const FrameEntry& frame(std::size_t i) const { return frames_.at(i); }
  const std::vector<FrameEntry>& frames() const { return frames_; }

  /// Decodes both images of frame i; a decode failure names the file.
  Result<StereoImages> load_frame(std::size_t i) const;

  const std::vector<ImuSample>& imu() const { return imu_; }
  const std::vector<PoseSample>& gt_poses() const { return gt_poses_; }
  /// gt/objects.jsonl, one JSON text a frame (validated as JSON objects), empty when absent.
  const std::vector<std::string>& gt_objects() const { return gt_objects_; }

  /// gt/depth/<t>.png (uint16 mm) or gt/disparity/<t>.png (uint16 disparity*256) of frame i;
  /// an empty Mat when the recording has none for that frame.
  Result<cv::Mat> load_gt_depth(std::size_t i) const;
  Result<cv::Mat> load_gt_disparity(std::size_t i) const;
  /// gt/labels/<t>.png (uint16 scene labels, sov/scene/labels.h) of frame i; empty when absent.
  Result<cv::Mat> load_gt_labels(std::size_t i) const;

 private:
  std::filesystem::path dir_;
  StereoCalibration calib_;
  std::vector<FrameEntry> frames_;
  std::vector<ImuSample> imu_;
  std::vector<PoseSample> gt_poses_;
  std::vector<std::string> gt_objects_;
};

/// \brief Writes a PNG (fast compression) under a temporary name and renames it into place, so a
/// file under its final name is always complete.
Status write_png_atomically(const std::filesystem::path& file, const cv::Mat& image);

/// \brief Writes a recording folder. Every index row is appended only after the files it names are
/// complete, so a recording cut short (power loss, stop) is still a valid, shorter recording.
class RecordingWriter {
 public:
  /// Creates DIR (it must be absent or empty) with calib.yaml and the camera folders.
  static Result<RecordingWriter> create(const std::filesystem::path& dir, const StereoCalibration& calib);

  RecordingWriter(RecordingWriter&&) noexcept;
  RecordingWriter& operator=(RecordingWriter&&) noexcept;
  ~RecordingWriter();

  /// Appends a stereo frame; timestamps must increase strictly; sizes must match calib.yaml.
  Status add_frame(TimestampNs t, const cv::Mat& left, const cv::Mat& right);
  Status add_imu(const ImuSample& sample);
  Status add_gt_pose(const PoseSample& pose);
  Status add_gt_depth(TimestampNs t, const cv::Mat& depth_mm_u16);
  Status add_gt_disparity(TimestampNs t, const cv::Mat& disparity_x256_u16);
  /// gt/labels/<t>.png: uint16 per pixel, 0 none (sky), 65535 ground, otherwise the object id.
  Status add_gt_labels(TimestampNs t, const cv::Mat& labels_u16);
  /// One line of gt/objects.jsonl (a JSON object without a trailing newline).
  Status add_gt_objects(const std::string& json_line);
  /// Flushes and closes every index; the writer is unusable afterwards.
  Status close();

  std::size_t frame_count() const;
  const std::filesystem::path& dir() const;

 private:
  struct Impl;
  explicit RecordingWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace sov::recording
