#include <fstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "png_check.h"
#include "sov/recording/recording.h"
#include "text_table.h"

namespace sov::recording {
namespace fs = std::filesystem;
using detail::at;

namespace {

/// A file name in an index must name a file inside the folder beside it.
Status check_file_name(const std::string& name, const fs::path& csv, int line) {
  if (name.empty() || name.find('/') != std::string::npos || name.find('\\') != std::string::npos ||
      name == "." || name == "..") {
    return make_error(ErrorCode::kInvalidInput, at(csv, line, "malformed row: bad file name '" + name + "'"));
  }
  return {};
}

struct CameraIndex {
  std::vector<TimestampNs> t;
  std::vector<fs::path> files;
  std::vector<int> lines;
};

Result<CameraIndex> read_camera_index(const fs::path& cam_dir) {
  const fs::path csv = cam_dir / "data.csv";
  auto rows = detail::read_csv(csv, 2);
  if (!rows) return rows.error();
  CameraIndex index;
  TimestampNs previous = -1;
  for (const auto& row : *rows) {
    auto t = detail::parse_timestamp(row.fields[0], csv, row.line);
    if (!t) return t.error();
    if (!index.t.empty()) {
      if (auto s = detail::check_increasing(previous, *t, csv, row.line); !s) return s.error();
    }
    if (auto s = check_file_name(row.fields[1], csv, row.line); !s) return s.error();
    previous = *t;
    index.t.push_back(*t);
    index.files.push_back(cam_dir / "data" / row.fields[1]);
    index.lines.push_back(row.line);
  }
  if (index.t.empty()) return make_error(ErrorCode::kInvalidInput, csv.string() + ": no frames");
  return index;
}

Status check_image(const fs::path& file, const StereoCalibration& calib, const fs::path& csv, int line) {
  if (file.extension() != ".png") {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
      return make_error(ErrorCode::kNotFound,
                        file.string() + ": missing image (listed at " + at(csv, line, "") + ")");
    }
    return {};
  }
  auto info = detail::check_png(file);
  if (!info) {
    return make_error(info.error().code, info.error().message + " (listed at " + csv.string() + ":" +
                                             std::to_string(line) + ")");
  }
  if (info->width != calib.image_width || info->height != calib.image_height) {
    return make_error(ErrorCode::kInvalidInput,
                      file.string() + ": image is " + std::to_string(info->width) + "x" +
                          std::to_string(info->height) + " but calib.yaml says " +
                          std::to_string(calib.image_width) + "x" + std::to_string(calib.image_height));
  }
  if (info->bit_depth != 8) {
    return make_error(ErrorCode::kInvalidInput, file.string() + ": camera images must be 8-bit");
  }
  return {};
}

Result<cv::Mat> decode_image(const fs::path& file) {
  cv::Mat img;
  try {
    img = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    return make_error(ErrorCode::kInvalidInput, file.string() + ": cannot decode image: " + e.err);
  }
  if (img.empty())
    return make_error(ErrorCode::kInvalidInput, file.string() + ": unreadable or corrupt image");
  if (img.depth() != CV_8U)
    return make_error(ErrorCode::kInvalidInput, file.string() + ": camera images must be 8-bit");
  if (img.channels() == 4) cv::cvtColor(img, img, cv::COLOR_BGRA2BGR);
  if (img.channels() != 1 && img.channels() != 3) {
    return make_error(ErrorCode::kInvalidInput, file.string() + ": images must be grey or BGR");
  }
  return img;
}

Result<cv::Mat> load_u16_if_present(const fs::path& file, const cv::Size& size) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return cv::Mat();
  auto info = detail::check_png(file);
  if (!info) return info.error();
  cv::Mat m = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  if (m.empty() || m.type() != CV_16UC1) {
    return make_error(ErrorCode::kInvalidInput, file.string() + ": must be a single-channel uint16 PNG");
  }
  if (m.size() != size)
    return make_error(ErrorCode::kInvalidInput, file.string() + ": size differs from calib.yaml");
  return m;
}

Result<std::vector<ImuSample>> read_imu(const fs::path& csv) {
  std::vector<ImuSample> out;
  auto rows = detail::read_csv(csv, 7);
  if (!rows) return rows.error();
  for (const auto& row : *rows) {
    auto t = detail::parse_timestamp(row.fields[0], csv, row.line);
    if (!t) return t.error();
    if (!out.empty()) {
      if (auto s = detail::check_increasing(out.back().t, *t, csv, row.line); !s) return s.error();
    }
    ImuSample s;
    s.t = *t;
    for (int k = 0; k < 6; ++k) {
      auto v = detail::parse_double(row.fields[1 + k], csv, row.line);
      if (!v) return v.error();
      (k < 3 ? s.gyro[k] : s.accel[k - 3]) = *v;
    }
    out.push_back(s);
  }
  return out;
}

Result<std::vector<PoseSample>> read_poses(const fs::path& csv) {
  std::vector<PoseSample> out;
  auto rows = detail::read_csv(csv, 8);
  if (!rows) return rows.error();
  for (const auto& row : *rows) {
    auto t = detail::parse_timestamp(row.fields[0], csv, row.line);
    if (!t) return t.error();
    if (!out.empty()) {
      if (auto s = detail::check_increasing(out.back().t, *t, csv, row.line); !s) return s.error();
    }
    PoseSample p;
    p.t = *t;
    double v[7];
    for (int k = 0; k < 7; ++k) {
      auto r = detail::parse_double(row.fields[1 + k], csv, row.line);
      if (!r) return r.error();
      v[k] = *r;
    }
    p.p = {v[0], v[1], v[2]};
    p.q_wxyz = {v[3], v[4], v[5], v[6]};
    const double n = cv::norm(p.q_wxyz);
    if (std::abs(n - 1.0) > 1e-3)
      return make_error(ErrorCode::kInvalidInput, at(csv, row.line, "quaternion is not unit length"));
    out.push_back(p);
  }
  return out;
}

Result<std::vector<std::string>> read_objects(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return make_error(ErrorCode::kNotFound, file.string() + ": unreadable");
  std::vector<std::string> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    auto j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.is_object() || !j.contains("t")) {
      return make_error(ErrorCode::kInvalidInput,
                        at(file, number, "not a JSON scene frame with a \"t\" field"));
    }
    out.push_back(std::move(line));
  }
  return out;
}

}  // namespace

Result<RecordingReader> RecordingReader::open(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    return make_error(ErrorCode::kNotFound, dir.string() + ": not a recording folder");
  RecordingReader r;
  r.dir_ = dir;
  auto calib = read_calibration(dir / "calib.yaml");
  if (!calib) return calib.error();
  r.calib_ = *calib;

  auto cam0 = read_camera_index(dir / "cam0");
  if (!cam0) return cam0.error();
  auto cam1 = read_camera_index(dir / "cam1");
  if (!cam1) return cam1.error();
  const fs::path csv0 = dir / "cam0" / "data.csv";
  const fs::path csv1 = dir / "cam1" / "data.csv";
  const std::size_t n = std::min(cam0->t.size(), cam1->t.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (cam0->t[i] != cam1->t[i]) {
      return make_error(
          ErrorCode::kInvalidInput,
          at(csv1, cam1->lines[i],
             "cam0/cam1 timestamp mismatch: " + std::to_string(cam1->t[i]) + " where cam0/data.csv line " +
                 std::to_string(cam0->lines[i]) + " has " + std::to_string(cam0->t[i])));
    }
  }
  if (cam0->t.size() != cam1->t.size()) {
    return make_error(ErrorCode::kInvalidInput, csv1.string() + ": cam0/cam1 timestamp mismatch: cam0 has " +
                                                    std::to_string(cam0->t.size()) + " frames, cam1 " +
                                                    std::to_string(cam1->t.size()));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (auto s = check_image(cam0->files[i], r.calib_, csv0, cam0->lines[i]); !s) return s.error();
    if (auto s = check_image(cam1->files[i], r.calib_, csv1, cam1->lines[i]); !s) return s.error();
    r.frames_.push_back({cam0->t[i], cam0->files[i], cam1->files[i]});
  }

  if (fs::exists(dir / "imu0" / "data.csv", ec)) {
    auto imu = read_imu(dir / "imu0" / "data.csv");
    if (!imu) return imu.error();
    r.imu_ = std::move(*imu);
  }
  if (fs::exists(dir / "gt" / "poses.csv", ec)) {
    auto poses = read_poses(dir / "gt" / "poses.csv");
    if (!poses) return poses.error();
    r.gt_poses_ = std::move(*poses);
  }
  if (fs::exists(dir / "gt" / "objects.jsonl", ec)) {
    auto objects = read_objects(dir / "gt" / "objects.jsonl");
    if (!objects) return objects.error();
    r.gt_objects_ = std::move(*objects);
  }
  return r;
}

Result<StereoImages> RecordingReader::load_frame(std::size_t i) const {
  if (i >= frames_.size())
    return make_error(ErrorCode::kInvalidInput, dir_.string() + ": no frame " + std::to_string(i));
  const FrameEntry& f = frames_[i];
  StereoImages out;
  out.t = f.t;
  auto left = decode_image(f.cam0);
  if (!left) return left.error();
  auto right = decode_image(f.cam1);
  if (!right) return right.error();
  if (left->size() != calib_.image_size() || right->size() != calib_.image_size()) {
    return make_error(ErrorCode::kInvalidInput, f.cam0.string() + ": size differs from calib.yaml");
  }
  out.left = std::move(*left);
  out.right = std::move(*right);
  return out;
}

Result<cv::Mat> RecordingReader::load_gt_depth(std::size_t i) const {
  return load_u16_if_present(dir_ / "gt" / "depth" / (std::to_string(frames_.at(i).t) + ".png"),
                             calib_.image_size());
}

Result<cv::Mat> RecordingReader::load_gt_disparity(std::size_t i) const {
  return load_u16_if_present(dir_ / "gt" / "disparity" / (std::to_string(frames_.at(i).t) + ".png"),
                             calib_.image_size());
}

Result<cv::Mat> RecordingReader::load_gt_labels(std::size_t i) const {
  return load_u16_if_present(dir_ / "gt" / "labels" / (std::to_string(frames_.at(i).t) + ".png"),
                             calib_.image_size());
}

}  // namespace sov::recording
