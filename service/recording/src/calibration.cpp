#include "sov/recording/calibration.h"

#include <cmath>
#include <sstream>

#include "sov/common/atomic_file.h"

namespace sov::recording {
namespace {

std::string where_key(const std::filesystem::path& file, const std::string& key) {
  return file.string() + ": key '" + key + "'";
}

/// OpenCV's parser reports "... in function '<file>(<line>): <what>'"; keep "<file>:<line>: <what>".
std::string parse_error_message(const std::filesystem::path& file, const cv::Exception& e) {
  const std::string& m = e.msg;
  const auto open = m.find("in function '");
  const auto close = m.rfind('\'');
  if (open != std::string::npos && close != std::string::npos && close > open + 13) {
    std::string inner = m.substr(open + 13, close - open - 13);
    const auto paren = inner.find('(');
    const auto colon = inner.find("): ");
    if (paren != std::string::npos && colon != std::string::npos && colon > paren) {
      return file.string() + ":" + inner.substr(paren + 1, colon - paren - 1) + ": " +
             inner.substr(colon + 3);
    }
    return file.string() + ": " + inner;
  }
  return file.string() + ": " + e.err;
}

Result<cv::Mat> read_matrix(const cv::FileStorage& fs, const std::filesystem::path& file,
                            const std::string& key, bool required) {
  cv::FileNode node = fs[key];
  if (node.empty() || node.isNone()) {
    if (!required) return cv::Mat();
    return make_error(ErrorCode::kInvalidInput, where_key(file, key) + " is missing");
  }
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception& e) {
    return make_error(ErrorCode::kInvalidInput, where_key(file, key) + " is not a matrix: " + e.msg);
  }
  if (m.empty()) return make_error(ErrorCode::kInvalidInput, where_key(file, key) + " is not a matrix");
  m.convertTo(m, CV_64F);
  for (auto it = m.begin<double>(); it != m.end<double>(); ++it) {
    if (!std::isfinite(*it)) {
      return make_error(ErrorCode::kInvalidInput, where_key(file, key) + " has a non-finite entry");
    }
  }
  return m;
}

Status expect_shape(const cv::Mat& m, int rows, int cols, const std::filesystem::path& file,
                    const std::string& key) {
  if (m.rows == rows && m.cols == cols) return {};
  std::ostringstream os;
  os << where_key(file, key) << " must be " << rows << "x" << cols << ", got " << m.rows << "x" << m.cols;
  return make_error(ErrorCode::kInvalidInput, os.str());
}

Result<int> read_int(const cv::FileStorage& fs, const std::filesystem::path& file, const std::string& key) {
  cv::FileNode node = fs[key];
  if (node.empty() || node.isNone()) {
    return make_error(ErrorCode::kInvalidInput, where_key(file, key) + " is missing");
  }
  if (!node.isInt())
    return make_error(ErrorCode::kInvalidInput, where_key(file, key) + " must be an integer");
  return static_cast<int>(node);
}

}  // namespace

StereoCalibration StereoCalibration::rectified_rig(int width, int height, double f_px, double cx, double cy,
                                                   double baseline_m) {
  StereoCalibration c;
  c.image_width = width;
  c.image_height = height;
  c.K0 = cv::Matx33d(f_px, 0, cx, 0, f_px, cy, 0, 0, 1);
  c.K1 = c.K0;
  c.D0 = cv::Mat::zeros(1, 5, CV_64F);
  c.D1 = cv::Mat::zeros(1, 5, CV_64F);
  c.R = cv::Matx33d::eye();
  c.T = cv::Vec3d(-baseline_m, 0, 0);
  c.rectified = true;
  return c;
}

Status validate_calibration(const StereoCalibration& c, const std::string& where) {
  auto bad = [&](const std::string& what) {
    return make_error(ErrorCode::kInvalidInput, where + ": " + what);
  };
  if (c.image_width <= 0 || c.image_height <= 0 || c.image_width > 16384 || c.image_height > 16384) {
    return bad("image_width and image_height must be in 1..16384");
  }
  for (const auto* K : {&c.K0, &c.K1}) {
    const char* name = K == &c.K0 ? "K0" : "K1";
    if (!((*K)(0, 0) > 0 && (*K)(1, 1) > 0)) return bad(std::string(name) + " needs positive focal lengths");
    if ((*K)(2, 2) != 1.0 || (*K)(1, 0) != 0.0 || (*K)(2, 0) != 0.0 || (*K)(2, 1) != 0.0) {
      return bad(std::string(name) + " must be upper triangular with K[2][2] = 1");
    }
  }
  for (const auto* D : {&c.D0, &c.D1}) {
    const char* name = D == &c.D0 ? "D0" : "D1";
    const int n = static_cast<int>(D->total());
    if (D->rows != 1 && D->cols != 1) return bad(std::string(name) + " must be a 1xN vector");
    if (n != 4 && n != 5 && n != 8) return bad(std::string(name) + " must have 4, 5 or 8 entries");
  }
  const double det = cv::determinant(cv::Mat(c.R));
  cv::Mat rtr = cv::Mat(c.R.t() * c.R) - cv::Mat::eye(3, 3, CV_64F);
  if (std::abs(det - 1.0) > 1e-3 || cv::norm(rtr, cv::NORM_INF) > 1e-3) return bad("R is not a rotation");
  if (!(c.baseline_m() > 1e-3)) return bad("T gives a baseline under 1 mm");
  if (c.rectified) {
    if (cv::norm(c.D0, cv::NORM_INF) != 0.0 || cv::norm(c.D1, cv::NORM_INF) != 0.0) {
      return bad("rectified is 1 but D0 or D1 is not zero");
    }
    if (cv::norm(cv::Mat(c.R) - cv::Mat::eye(3, 3, CV_64F), cv::NORM_INF) > 1e-9) {
      return bad("rectified is 1 but R is not the identity");
    }
    if (!(c.T[0] < 0) || std::abs(c.T[1]) > 1e-9 || std::abs(c.T[2]) > 1e-9) {
      return bad("rectified is 1 but T is not [-baseline, 0, 0]");
    }
    if (std::abs(c.K0(0, 0) - c.K1(0, 0)) > 1e-9 || std::abs(c.K0(1, 1) - c.K1(1, 1)) > 1e-9 ||
        std::abs(c.K0(1, 2) - c.K1(1, 2)) > 1e-9) {
      return bad("rectified is 1 but K0 and K1 differ in focal length or cy");
    }
  }
  if (c.T_imu_cam0) {
    const cv::Matx44d& M = *c.T_imu_cam0;
    cv::Matx33d Rm(M(0, 0), M(0, 1), M(0, 2), M(1, 0), M(1, 1), M(1, 2), M(2, 0), M(2, 1), M(2, 2));
    cv::Mat e = cv::Mat(Rm.t() * Rm) - cv::Mat::eye(3, 3, CV_64F);
    if (cv::norm(e, cv::NORM_INF) > 1e-3 || M(3, 0) != 0 || M(3, 1) != 0 || M(3, 2) != 0 || M(3, 3) != 1) {
      return bad("T_imu_cam0 is not a rigid transform");
    }
  }
  return {};
}

Result<StereoCalibration> read_calibration(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    return make_error(ErrorCode::kNotFound, file.string() + ": missing calibration file");
  }
  cv::FileStorage fs;
  try {
    if (!fs.open(file.string(), cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML)) {
      return make_error(ErrorCode::kInvalidInput, file.string() + ": cannot be parsed as OpenCV YAML");
    }
  } catch (const cv::Exception& e) {
    return make_error(ErrorCode::kInvalidInput, parse_error_message(file, e));
  }
  StereoCalibration c;
  auto w = read_int(fs, file, "image_width");
  if (!w) return w.error();
  auto h = read_int(fs, file, "image_height");
  if (!h) return h.error();
  c.image_width = *w;
  c.image_height = *h;
  struct MatSpec {
    const char* key;
    int rows, cols;
  };
  cv::Mat m[6];
  const MatSpec specs[6] = {{"K0", 3, 3}, {"D0", 0, 0}, {"K1", 3, 3}, {"D1", 0, 0}, {"R", 3, 3}, {"T", 3, 1}};
  for (int i = 0; i < 6; ++i) {
    auto r = read_matrix(fs, file, specs[i].key, true);
    if (!r) return r.error();
    m[i] = *r;
    if (specs[i].rows > 0) {
      cv::Mat shaped = m[i];
      if (std::string(specs[i].key) == "T" && shaped.rows == 1 && shaped.cols == 3) shaped = shaped.t();
      if (auto s = expect_shape(shaped, specs[i].rows, specs[i].cols, file, specs[i].key); !s)
        return s.error();
      m[i] = shaped;
    }
  }
  c.K0 = cv::Matx33d(m[0]);
  c.D0 = m[1].reshape(1, 1).clone();
  c.K1 = cv::Matx33d(m[2]);
  c.D1 = m[3].reshape(1, 1).clone();
  c.R = cv::Matx33d(m[4]);
  c.T = cv::Vec3d(m[5].at<double>(0), m[5].at<double>(1), m[5].at<double>(2));
  auto rect = read_int(fs, file, "rectified");
  if (!rect) return rect.error();
  if (*rect != 0 && *rect != 1)
    return make_error(ErrorCode::kInvalidInput, where_key(file, "rectified") + " must be 0 or 1");
  c.rectified = *rect == 1;
  auto imu = read_matrix(fs, file, "T_imu_cam0", false);
  if (!imu) return imu.error();
  if (!imu->empty()) {
    if (auto s = expect_shape(*imu, 4, 4, file, "T_imu_cam0"); !s) return s.error();
    c.T_imu_cam0 = cv::Matx44d(*imu);
  }
  if (auto s = validate_calibration(c, file.string()); !s) return s.error();
  return c;
}

Status write_calibration(const std::filesystem::path& file, const StereoCalibration& c) {
  if (auto s = validate_calibration(c, file.string()); !s) return s;
  cv::FileStorage fs(".yaml",
                     cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  fs << "image_width" << c.image_width << "image_height" << c.image_height;
  fs << "K0" << cv::Mat(c.K0) << "D0" << c.D0 << "K1" << cv::Mat(c.K1) << "D1" << c.D1;
  fs << "R" << cv::Mat(c.R) << "T" << cv::Mat(c.T);
  fs << "rectified" << (c.rectified ? 1 : 0);
  if (c.T_imu_cam0) fs << "T_imu_cam0" << cv::Mat(*c.T_imu_cam0);
  return write_file_atomically(file, fs.releaseAndGetString());
}

}  // namespace sov::recording
