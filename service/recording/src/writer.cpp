#include <unistd.h>
#include <cstdio>
#include <fstream>
#include <iomanip>

#include <opencv2/imgcodecs.hpp>

#include "sov/recording/recording.h"

namespace sov::recording {
namespace fs = std::filesystem;

namespace {

constexpr const char* kCamHeader = "#timestamp [ns],filename";
constexpr const char* kImuHeader =
    "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
    "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]";
constexpr const char* kPoseHeader = "#timestamp [ns],p_x [m],p_y [m],p_z [m],q_w,q_x,q_y,q_z";

}  // namespace

Status write_png_atomically(const fs::path& file, const cv::Mat& img) {
  const fs::path tmp = file.string() + ".partial.png";
  bool ok = false;
  try {
    ok = cv::imwrite(tmp.string(), img, {cv::IMWRITE_PNG_COMPRESSION, 1});
  } catch (const cv::Exception& e) {
    return make_error(ErrorCode::kIo, file.string() + ": " + e.err);
  }
  if (!ok) return make_error(ErrorCode::kIo, file.string() + ": cannot write PNG");
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) return make_error(ErrorCode::kIo, file.string() + ": " + ec.message());
  return {};
}

struct RecordingWriter::Impl {
  fs::path dir;
  StereoCalibration calib;
  std::ofstream cam0, cam1, imu, poses, objects;
  std::size_t frames = 0;
  TimestampNs last_frame = -1, last_imu = -1, last_pose = -1;
  bool closed = false;

  Status open_index(std::ofstream& out, const fs::path& file, const char* header) {
    if (out.is_open()) return {};
    std::error_code ec;
    fs::create_directories(file.parent_path(), ec);
    if (ec) return make_error(ErrorCode::kIo, file.parent_path().string() + ": " + ec.message());
    out.open(file, std::ios::out | std::ios::trunc);
    if (!out) return make_error(ErrorCode::kIo, file.string() + ": cannot open for writing");
    if (header) out << header << '\n';
    return {};
  }

  Status flushed(std::ofstream& out, const fs::path& file) {
    out.flush();
    if (!out) return make_error(ErrorCode::kIo, file.string() + ": write failed");
    return {};
  }

  Status check_open() const {
    if (closed) return make_error(ErrorCode::kInternal, dir.string() + ": recording already closed");
    return {};
  }
};

RecordingWriter::RecordingWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RecordingWriter::RecordingWriter(RecordingWriter&&) noexcept = default;
RecordingWriter& RecordingWriter::operator=(RecordingWriter&&) noexcept = default;
RecordingWriter::~RecordingWriter() {
  if (impl_ && !impl_->closed) (void)close();
}

Result<RecordingWriter> RecordingWriter::create(const fs::path& dir, const StereoCalibration& calib) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !(fs::is_directory(dir, ec) && fs::is_empty(dir, ec))) {
    return make_error(ErrorCode::kInvalidInput, dir.string() + ": exists and is not an empty folder");
  }
  if (auto s = validate_calibration(calib, dir.string() + "/calib.yaml"); !s) return s.error();
  auto impl = std::make_unique<Impl>();
  impl->dir = dir;
  impl->calib = calib;
  for (const char* sub : {"cam0/data", "cam1/data"}) {
    fs::create_directories(dir / sub, ec);
    if (ec) return make_error(ErrorCode::kIo, (dir / sub).string() + ": " + ec.message());
  }
  if (auto s = write_calibration(dir / "calib.yaml", calib); !s) return s.error();
  if (auto s = impl->open_index(impl->cam0, dir / "cam0" / "data.csv", kCamHeader); !s) return s.error();
  if (auto s = impl->open_index(impl->cam1, dir / "cam1" / "data.csv", kCamHeader); !s) return s.error();
  return RecordingWriter(std::move(impl));
}

Status RecordingWriter::add_frame(TimestampNs t, const cv::Mat& left, const cv::Mat& right) {
  Impl& m = *impl_;
  if (auto s = m.check_open(); !s) return s;
  if (t <= m.last_frame)
    return make_error(ErrorCode::kInvalidInput, m.dir.string() + ": frame timestamps must increase");
  for (const cv::Mat* img : {&left, &right}) {
    if (img->size() != m.calib.image_size() || img->depth() != CV_8U ||
        (img->channels() != 1 && img->channels() != 3)) {
      return make_error(ErrorCode::kInvalidInput,
                        m.dir.string() + ": frame must be 8-bit grey or BGR at the calibrated size");
    }
  }
  const std::string name = std::to_string(t) + ".png";
  if (auto s = write_png_atomically(m.dir / "cam0" / "data" / name, left); !s) return s;
  if (auto s = write_png_atomically(m.dir / "cam1" / "data" / name, right); !s) return s;
  m.cam0 << t << ',' << name << '\n';
  m.cam1 << t << ',' << name << '\n';
  if (auto s = m.flushed(m.cam0, m.dir / "cam0" / "data.csv"); !s) return s;
  if (auto s = m.flushed(m.cam1, m.dir / "cam1" / "data.csv"); !s) return s;
  m.last_frame = t;
  ++m.frames;
  return {};
}

Status RecordingWriter::add_imu(const ImuSample& s) {
  Impl& m = *impl_;
  if (auto st = m.check_open(); !st) return st;
  if (s.t <= m.last_imu)
    return make_error(ErrorCode::kInvalidInput, m.dir.string() + ": IMU timestamps must increase");
  const fs::path file = m.dir / "imu0" / "data.csv";
  if (auto st = m.open_index(m.imu, file, kImuHeader); !st) return st;
  m.imu << s.t << std::setprecision(17);
  for (int k = 0; k < 3; ++k) m.imu << ',' << s.gyro[k];
  for (int k = 0; k < 3; ++k) m.imu << ',' << s.accel[k];
  m.imu << '\n';
  m.last_imu = s.t;
  return m.flushed(m.imu, file);
}

Status RecordingWriter::add_gt_pose(const PoseSample& p) {
  Impl& m = *impl_;
  if (auto st = m.check_open(); !st) return st;
  if (p.t <= m.last_pose)
    return make_error(ErrorCode::kInvalidInput, m.dir.string() + ": pose timestamps must increase");
  const fs::path file = m.dir / "gt" / "poses.csv";
  if (auto st = m.open_index(m.poses, file, kPoseHeader); !st) return st;
  m.poses << p.t << std::setprecision(17);
  for (int k = 0; k < 3; ++k) m.poses << ',' << p.p[k];
  for (int k = 0; k < 4; ++k) m.poses << ',' << p.q_wxyz[k];
  m.poses << '\n';
  m.last_pose = p.t;
  return m.flushed(m.poses, file);
}

static Status write_gt_u16(const fs::path& dir, TimestampNs t, const cv::Mat& img, const cv::Size& size) {
  if (img.type() != CV_16UC1 || img.size() != size) {
    return make_error(ErrorCode::kInvalidInput,
                      dir.string() + ": ground truth must be uint16 at the calibrated size");
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return make_error(ErrorCode::kIo, dir.string() + ": " + ec.message());
  return write_png_atomically(dir / (std::to_string(t) + ".png"), img);
}

Status RecordingWriter::add_gt_depth(TimestampNs t, const cv::Mat& depth_mm_u16) {
  if (auto st = impl_->check_open(); !st) return st;
  return write_gt_u16(impl_->dir / "gt" / "depth", t, depth_mm_u16, impl_->calib.image_size());
}

Status RecordingWriter::add_gt_disparity(TimestampNs t, const cv::Mat& disparity_x256_u16) {
  if (auto st = impl_->check_open(); !st) return st;
  return write_gt_u16(impl_->dir / "gt" / "disparity", t, disparity_x256_u16, impl_->calib.image_size());
}

Status RecordingWriter::add_gt_labels(TimestampNs t, const cv::Mat& labels_u16) {
  if (auto st = impl_->check_open(); !st) return st;
  return write_gt_u16(impl_->dir / "gt" / "labels", t, labels_u16, impl_->calib.image_size());
}

Status RecordingWriter::add_gt_objects(const std::string& json_line) {
  Impl& m = *impl_;
  if (auto st = m.check_open(); !st) return st;
  if (json_line.find('\n') != std::string::npos) {
    return make_error(ErrorCode::kInvalidInput, m.dir.string() + ": an objects.jsonl entry must be one line");
  }
  const fs::path file = m.dir / "gt" / "objects.jsonl";
  if (auto st = m.open_index(m.objects, file, nullptr); !st) return st;
  m.objects << json_line << '\n';
  return m.flushed(m.objects, file);
}

Status RecordingWriter::close() {
  Impl& m = *impl_;
  if (m.closed) return {};
  m.closed = true;
  Status result;
  for (std::ofstream* out : {&m.cam0, &m.cam1, &m.imu, &m.poses, &m.objects}) {
    if (!out->is_open()) continue;
    out->flush();
    if (!*out && result) result = make_error(ErrorCode::kIo, m.dir.string() + ": write failed");
    out->close();
  }
  return result;
}

std::size_t RecordingWriter::frame_count() const {
  return impl_->frames;
}
const fs::path& RecordingWriter::dir() const {
  return impl_->dir;
}

}  // namespace sov::recording
