// sov-eval-footprint on a synthetic recording whose gt/disparity is a level ground 1.6 m below the
// camera with a box face 6.1 m ahead, and its bad-input exits.

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "sov/recording/recording.h"
#include "test_support.h"

namespace sov {
namespace {

constexpr int kWidth = 320, kHeight = 240;
constexpr double kF = 200, kCx = 160, kCy = 120, kBaseline = 0.12, kCameraHeight = 1.6;
constexpr double kBoxZ = 6.1, kBoxHalfWidth = 0.5, kBoxHeight = 1.0;

/// uint16 disparity * 256 of the ground (rows below the horizon) and the box's front face.
cv::Mat ground_and_box_disparity() {
  cv::Mat d = cv::Mat::zeros(kHeight, kWidth, CV_16UC1);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      double z = v > kCy ? kF * kCameraHeight / (v - kCy) : 0.0;  // the ground: y = 1.6
      const double x_box = (u - kCx) * kBoxZ / kF, y_box = (v - kCy) * kBoxZ / kF;
      if (std::abs(x_box) <= kBoxHalfWidth && y_box <= kCameraHeight && y_box >= kCameraHeight - kBoxHeight)
        z = kBoxZ;
      if (z > 0)
        d.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::lround(256.0 * kF * kBaseline / z));
    }
  }
  return d;
}

/// Two frames; only the first has gt/disparity.
void write_recording(const std::filesystem::path& dir) {
  auto calib = recording::StereoCalibration::rectified_rig(kWidth, kHeight, kF, kCx, kCy, kBaseline);
  auto writer = recording::RecordingWriter::create(dir, calib);
  ASSERT_TRUE(writer.ok()) << writer.error().message;
  for (int i = 0; i < 2; ++i) {
    const cv::Mat left = test::textured_image(kWidth, kHeight, i + 1);
    cv::Mat right(left.size(), left.type(), cv::Scalar(0));
    left.colRange(4, kWidth).copyTo(right.colRange(0, kWidth - 4));
    const TimestampNs t = 1'000'000'000LL + i * 66'666'667LL;
    ASSERT_TRUE(writer->add_frame(t, left, right).ok());
    if (i == 0) {
      ASSERT_TRUE(writer->add_gt_disparity(t, ground_and_box_disparity()).ok());
    }
  }
  ASSERT_TRUE(writer->close().ok());
}

/// The value of the line `key: value` (not the first line) in a tool's output; NaN when absent.
double value_of(const std::string& out, const std::string& key) {
  const std::string needle = "\n" + key + ": ";
  const auto at = out.find(needle);
  if (at == std::string::npos) return std::nan("");
  return std::stod(out.substr(at + needle.size()));
}

std::string bin() {
  return (test::bin_dir() / "sov-eval-footprint").string();
}

TEST(SovEvalFootprint, ScoresTheFramesWithGroundTruthAndPrintsEveryKey) {
  test::TempDir dir;
  write_recording(dir / "rec");
  const auto r =
      test::run_command(bin() + " --recording " + (dir / "rec").string() + " --per-frame", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* key : {"frames: 2\n",
                          "frames_scored: 1\n",
                          "frames_without_gt: 1\n",
                          "frames_without_plane: 0\n",
                          "objects: ",
                          "note: ",
                          "our_points: ",
                          "our_cells: ",
                          "precision: ",
                          "recall: ",
                          "precision_tol1: ",
                          "recall_tol1: ",
                          "all_our_points: ",
                          "all_our_cells: ",
                          "all_precision: ",
                          "all_recall: ",
                          "all_precision_tol1: ",
                          "all_recall_tol1: ",
                          "frame.0.health: ",
                          "frame.0.our_cells: ",
                          "frame.0.our_plane_height_m: "}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " missing in\n" << r.out;
  }
  EXPECT_EQ(r.out.find("frame.1."), std::string::npos) << "frame 1 has no ground truth";
  // The plane is the level ground 1.6 m down; the box face (|x| <= 0.49 m at 6.1 m: lateral cells
  // 22..27 of 0.2 m from -5 m) occupies 6 cells of one row, the ground none.
  EXPECT_NEAR(value_of(r.out, "frame.0.gt_plane_height_m"), kCameraHeight, 0.005) << r.out;
  EXPECT_NEAR(value_of(r.out, "frame.0.gt_plane_tilt_deg"), 0.0, 0.1) << r.out;
  EXPECT_EQ(value_of(r.out, "gt_cells"), 6) << r.out;
  EXPECT_EQ(value_of(r.out, "frame.0.gt_cells"), 6) << r.out;

  // A coarser grid: the face spans lateral cells 4 and 5 of 1 m.
  const auto coarse =
      test::run_command(bin() + " --recording " + (dir / "rec").string() + " --cell 1", dir.path());
  ASSERT_EQ(coarse.exit_code, 0) << coarse.err;
  EXPECT_EQ(value_of(coarse.out, "gt_cells"), 2) << coarse.out;
  EXPECT_EQ(coarse.out.find("frame.0."), std::string::npos) << "per-frame keys only with --per-frame";
}

TEST(SovEvalFootprint, BadInputExitsWith2) {
  test::TempDir dir;
  const auto missing = test::run_command(bin(), dir.path());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("--recording"), std::string::npos) << missing.err;

  test::write_small_recording(dir / "no_gt");
  const auto no_gt = test::run_command(bin() + " --recording " + (dir / "no_gt").string(), dir.path());
  EXPECT_EQ(no_gt.exit_code, 2);
  EXPECT_NE(no_gt.err.find("no frame has gt/disparity"), std::string::npos) << no_gt.err;

  for (const char* bad :
       {"--cell abc", "--cell 0", "--voi-forward -3", "--min-points 0", "--voi-half-width nan"}) {
    const auto r =
        test::run_command(bin() + " --recording " + (dir / "no_gt").string() + " " + bad, dir.path());
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find(std::string(bad).substr(0, std::string(bad).find(' '))), std::string::npos) << r.err;
  }
  const auto absent = test::run_command(bin() + " --recording " + (dir / "absent").string(), dir.path());
  EXPECT_EQ(absent.exit_code, 2);
}

}  // namespace
}  // namespace sov
