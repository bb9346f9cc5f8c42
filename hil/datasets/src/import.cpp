#include "sov/datasets/import.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sov/recording/recording.h"

namespace sov::datasets {
namespace fs = std::filesystem;
using recording::RecordingWriter;
using recording::StereoCalibration;

namespace {

using Matrix34 = std::vector<double>;  // row-major 3x4 projection matrix

/// KITTI calibration text: lines "NAME: 12 numbers", or bare lines of 12 numbers (odometry's
/// calib.txt), which are named P0, P1, ... in order.
Result<std::map<std::string, Matrix34>> read_kitti_calib(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return make_error(ErrorCode::kNotFound, file.string() + ": missing calibration");
  std::map<std::string, Matrix34> out;
  std::string line;
  int bare = 0;
  while (std::getline(in, line)) {
    std::string name;
    if (const auto colon = line.find(':'); colon != std::string::npos) {
      name = line.substr(0, colon);
      line = line.substr(colon + 1);
    } else {
      name = std::string("P").append(std::to_string(bare++));
    }
    std::istringstream is(line);
    Matrix34 values;
    double v;
    while (is >> v) values.push_back(v);
    if (values.size() == 12) out[name] = values;
  }
  return out;
}

StereoCalibration rig_from_projections(const Matrix34& left, const Matrix34& right, cv::Size size) {
  const double f = left[0];
  // P = K [I | t]: P[0][3] = f * t_x; the baseline is the difference of the two t_x.
  const double baseline = (left[3] - right[3]) / f;
  return StereoCalibration::rectified_rig(size.width, size.height, f, left[2], left[6], baseline);
}

/// Published rectified calibrations by image size, for KITTI frames that ship no calibration file
/// (../shared/data/kitti2012/README.md and kitti2015/README.md give the values and their source).
bool kitti_calibration_by_size(cv::Size size, StereoCalibration& calib) {
  struct Known {
    int w, h;
    double f, cx, cy, baseline;
  };
  static const Known kKnown[] = {
      {1242, 375, 721.5377, 609.5593, 172.8540, 0.5327},  // 2011_09_26 (KITTI 2015)
      {1226, 370, 707.0912, 601.8873, 183.1104, 0.5379},  // 2011_09_30, colour pair (KITTI 2012 000000)
      {1241, 376, 718.856, 607.1928, 185.2157, 0.5323},   // 2011_10_03, colour pair
  };
  for (const Known& k : kKnown) {
    if (k.w == size.width && k.h == size.height) {
      calib = StereoCalibration::rectified_rig(k.w, k.h, k.f, k.cx, k.cy, k.baseline);
      return true;
    }
  }
  return false;
}

Result<cv::Mat> read_image(const fs::path& file, int flags) {
  cv::Mat img = cv::imread(file.string(), flags);
  if (img.empty()) return make_error(ErrorCode::kNotFound, file.string() + ": missing or unreadable image");
  return img;
}

cv::Mat disparity_to_u16(const cv::Mat& disparity_px) {
  cv::Mat out;
  disparity_px.convertTo(out, CV_16U, 256.0);
  return out;
}

struct KittiLayout {
  const char* left;
  const char* right;
  const char* disp;
  const char* calib_dir;
  const char* p_left;
  const char* p_right;
};

KittiLayout kitti_layout(Kind kind) {
  if (kind == Kind::kKitti2015)
    return {"image_2", "image_3", "disp_occ_0", "calib_cam_to_cam", "P_rect_02", "P_rect_03"};
  return {"colored_0", "colored_1", "disp_occ", "calib", "P2", "P3"};
}

Status import_kitti_stereo(const ImportRequest& r) {
  const KittiLayout lay = kitti_layout(r.kind);
  if (r.frame.empty())
    return make_error(ErrorCode::kInvalidInput, "KITTI stereo import needs a frame id (e.g. 000000)");
  const std::string name = r.frame + "_10.png";
  auto left = read_image(r.source / lay.left / name, cv::IMREAD_COLOR);
  if (!left) return left.error();
  auto right = read_image(r.source / lay.right / name, cv::IMREAD_COLOR);
  if (!right) return right.error();
  if (left->size() != right->size()) {
    return make_error(ErrorCode::kInvalidInput,
                      (r.source / lay.right / name).string() + ": size differs from the left image");
  }
  StereoCalibration calib;
  const fs::path calib_file = r.source / lay.calib_dir / (r.frame + ".txt");
  if (fs::exists(calib_file)) {
    auto c = read_kitti_calib(calib_file);
    if (!c) return c.error();
    if (!c->count(lay.p_left) || !c->count(lay.p_right)) {
      return make_error(ErrorCode::kInvalidInput,
                        calib_file.string() + ": no " + lay.p_left + "/" + lay.p_right);
    }
    calib = rig_from_projections(c->at(lay.p_left), c->at(lay.p_right), left->size());
  } else if (!kitti_calibration_by_size(left->size(), calib)) {
    return make_error(ErrorCode::kNotFound,
                      calib_file.string() + ": missing, and no published calibration for this image size");
  }
  auto writer = RecordingWriter::create(r.out, calib);
  if (!writer) return writer.error();
  const TimestampNs t = 0;
  if (auto s = writer->add_frame(t, *left, *right); !s) return s;
  const fs::path disp = r.source / lay.disp / name;
  if (fs::exists(disp)) {
    auto gt = read_image(disp, cv::IMREAD_UNCHANGED);
    if (!gt) return gt.error();
    if (gt->type() != CV_16UC1)
      return make_error(ErrorCode::kInvalidInput, disp.string() + ": expected uint16 disparity");
    if (auto s = writer->add_gt_disparity(t, *gt); !s) return s;
  }
  return writer->close();
}

/// Middlebury PFM: "Pf" header, width height, scale (negative = little-endian), rows bottom-up.
Result<cv::Mat> read_pfm(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return make_error(ErrorCode::kNotFound, file.string() + ": missing");
  std::string magic;
  int w = 0, h = 0;
  double scale = 0;
  in >> magic >> w >> h >> scale;
  in.get();
  if (magic != "Pf" || w <= 0 || h <= 0 || w > 20000 || h > 20000 || scale >= 0) {
    return make_error(ErrorCode::kInvalidInput, file.string() + ": not a little-endian greyscale PFM");
  }
  cv::Mat m(h, w, CV_32FC1);
  for (int v = h - 1; v >= 0; --v) {
    in.read(reinterpret_cast<char*>(m.ptr<float>(v)), static_cast<std::streamsize>(w) * 4);
  }
  if (!in) return make_error(ErrorCode::kInvalidInput, file.string() + ": truncated PFM");
  // Unknown disparities are +inf; they become 0 (invalid).
  cv::patchNaNs(m, 0);
  m.setTo(0, m == std::numeric_limits<float>::infinity());
  return m;
}

Status import_middlebury(const ImportRequest& r) {
  cv::Mat left, right, gt;
  StereoCalibration calib;
  if (fs::exists(r.source / "im0.png")) {  // 2014 layout with calib.txt
    auto l = read_image(r.source / "im0.png", cv::IMREAD_COLOR);
    if (!l) return l.error();
    auto rr = read_image(r.source / "im1.png", cv::IMREAD_COLOR);
    if (!rr) return rr.error();
    left = *l;
    right = *rr;
    std::ifstream in(r.source / "calib.txt");
    if (!in) return make_error(ErrorCode::kNotFound, (r.source / "calib.txt").string() + ": missing");
    std::map<std::string, std::string> kv;
    std::string line;
    while (std::getline(in, line)) {
      if (const auto eq = line.find('='); eq != std::string::npos)
        kv[line.substr(0, eq)] = line.substr(eq + 1);
    }
    double f = 0, cx = 0, cy = 0;
    if (std::sscanf(kv["cam0"].c_str(), "[%lf 0 %lf; 0 %*f %lf", &f, &cx, &cy) != 3 ||
        !kv.count("baseline")) {
      return make_error(ErrorCode::kInvalidInput,
                        (r.source / "calib.txt").string() + ": no cam0 or baseline");
    }
    calib =
        StereoCalibration::rectified_rig(left.cols, left.rows, f, cx, cy, std::stod(kv["baseline"]) / 1000.0);
    auto pfm = read_pfm(r.source / "disp0GT.pfm");
    if (!pfm) return pfm.error();
    gt = *pfm;
  } else {  // 2001/2003 layout: imL, imR, groundtruth scaled by info.txt's factor
    auto l = read_image(r.source / "imL.png", cv::IMREAD_COLOR);
    if (!l) return l.error();
    auto rr = read_image(r.source / "imR.png", cv::IMREAD_COLOR);
    if (!rr) return rr.error();
    left = *l;
    right = *rr;
    std::ifstream info(r.source / "info.txt");
    double factor = 0;
    if (!(info >> factor) || factor <= 0) {
      return make_error(ErrorCode::kInvalidInput,
                        (r.source / "info.txt").string() + ": no ground-truth scale factor");
    }
    auto g = read_image(r.source / "groundtruth.png", cv::IMREAD_GRAYSCALE);
    if (!g) return g.error();
    g->convertTo(gt, CV_32F, 1.0 / factor);
    // No metric calibration ships with these scenes: a nominal rig (f = width, 10 cm), disparity only.
    calib = StereoCalibration::rectified_rig(left.cols, left.rows, left.cols, left.cols / 2.0,
                                             left.rows / 2.0, 0.1);
  }
  auto writer = RecordingWriter::create(r.out, calib);
  if (!writer) return writer.error();
  if (auto s = writer->add_frame(0, left, right); !s) return s;
  if (auto s = writer->add_gt_disparity(0, disparity_to_u16(gt)); !s) return s;
  return writer->close();
}

cv::Vec4d quaternion_wxyz(const cv::Matx33d& R) {
  const double tr = R(0, 0) + R(1, 1) + R(2, 2);
  cv::Vec4d q;
  if (tr > 0) {
    const double s = std::sqrt(tr + 1.0) * 2;
    q = {0.25 * s, (R(2, 1) - R(1, 2)) / s, (R(0, 2) - R(2, 0)) / s, (R(1, 0) - R(0, 1)) / s};
  } else if (R(0, 0) > R(1, 1) && R(0, 0) > R(2, 2)) {
    const double s = std::sqrt(1.0 + R(0, 0) - R(1, 1) - R(2, 2)) * 2;
    q = {(R(2, 1) - R(1, 2)) / s, 0.25 * s, (R(0, 1) + R(1, 0)) / s, (R(0, 2) + R(2, 0)) / s};
  } else if (R(1, 1) > R(2, 2)) {
    const double s = std::sqrt(1.0 + R(1, 1) - R(0, 0) - R(2, 2)) * 2;
    q = {(R(0, 2) - R(2, 0)) / s, (R(0, 1) + R(1, 0)) / s, 0.25 * s, (R(1, 2) + R(2, 1)) / s};
  } else {
    const double s = std::sqrt(1.0 + R(2, 2) - R(0, 0) - R(1, 1)) * 2;
    q = {(R(1, 0) - R(0, 1)) / s, (R(0, 2) + R(2, 0)) / s, (R(1, 2) + R(2, 1)) / s, 0.25 * s};
  }
  return q / cv::norm(q);
}

Status import_kitti_odometry(const ImportRequest& r) {
  auto c = read_kitti_calib(r.source / "calib.txt");
  if (!c) return c.error();
  if (!c->count("P0") || !c->count("P1")) {
    return make_error(ErrorCode::kInvalidInput, (r.source / "calib.txt").string() + ": needs P0 and P1");
  }
  std::ifstream poses(r.source / "poses.txt");
  std::vector<Matrix34> gt;
  for (std::string line; std::getline(poses, line);) {
    std::istringstream is(line);
    Matrix34 m;
    double v;
    while (is >> v) m.push_back(v);
    if (m.size() == 12) gt.push_back(m);
  }
  std::vector<fs::path> lefts;
  for (const auto& e : fs::directory_iterator(r.source / "image_0")) lefts.push_back(e.path());
  std::sort(lefts.begin(), lefts.end());
  if (lefts.empty()) return make_error(ErrorCode::kNotFound, (r.source / "image_0").string() + ": no images");
  auto first = read_image(lefts[0], cv::IMREAD_GRAYSCALE);
  if (!first) return first.error();
  auto writer = RecordingWriter::create(r.out, rig_from_projections(c->at("P0"), c->at("P1"), first->size()));
  if (!writer) return writer.error();
  const std::size_t n = r.max_frames < 0 ? lefts.size() : std::min<std::size_t>(lefts.size(), r.max_frames);
  for (std::size_t i = 0; i < n; ++i) {
    auto l = read_image(lefts[i], cv::IMREAD_GRAYSCALE);
    if (!l) return l.error();
    auto rr = read_image(r.source / "image_1" / lefts[i].filename(), cv::IMREAD_GRAYSCALE);
    if (!rr) return rr.error();
    const TimestampNs t = static_cast<TimestampNs>(i) * 100'000'000;  // KITTI odometry runs at 10 Hz
    if (auto s = writer->add_frame(t, *l, *rr); !s) return s;
    if (i < gt.size()) {
      const Matrix34& m = gt[i];
      cv::Matx33d R(m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]);
      if (auto s = writer->add_gt_pose({t, {m[3], m[7], m[11]}, quaternion_wxyz(R)}); !s) return s;
    }
  }
  return writer->close();
}

}  // namespace

Result<Kind> parse_kind(const std::string& name) {
  if (name == "kitti2015") return Kind::kKitti2015;
  if (name == "kitti2012") return Kind::kKitti2012;
  if (name == "middlebury") return Kind::kMiddlebury;
  if (name == "kitti-odometry") return Kind::kKittiOdometry;
  return make_error(ErrorCode::kInvalidInput, "unknown data set kind '" + name +
                                                  "' (kitti2015, kitti2012, middlebury, kitti-odometry)");
}

std::vector<std::string> kitti_frames_with_gt(const fs::path& source, Kind kind) {
  std::vector<std::string> ids;
  std::error_code ec;
  const fs::path dir = source / kitti_layout(kind).disp;
  if (!fs::is_directory(dir, ec)) return ids;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 7 && name.substr(name.size() - 7) == "_10.png")
      ids.push_back(name.substr(0, name.size() - 7));
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

Status import_dataset(const ImportRequest& request) {
  try {
    switch (request.kind) {
      case Kind::kKitti2015:
      case Kind::kKitti2012: return import_kitti_stereo(request);
      case Kind::kMiddlebury: return import_middlebury(request);
      case Kind::kKittiOdometry: return import_kitti_odometry(request);
    }
  } catch (const std::exception& e) {  // cv::Exception, std::filesystem errors
    return make_error(ErrorCode::kIo, request.source.string() + ": " + e.what());
  }
  return make_error(ErrorCode::kInternal, "unknown kind");
}

}  // namespace sov::datasets
