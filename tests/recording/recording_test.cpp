#include <opencv2/imgcodecs.hpp>

#include "sov/recording/recording.h"
#include "test_support.h"

namespace sov::recording {
namespace {

namespace fs = std::filesystem;
using test::read_text;
using test::TempDir;
using test::write_text;
using ::testing::HasSubstr;

class RecordingTest : public ::testing::Test {
 protected:
  void SetUp() override { test::write_small_recording(rec_); }

  Error open_error() {
    auto r = RecordingReader::open(rec_);
    EXPECT_FALSE(r.ok()) << "the reader accepted a bad recording";
    return r.ok() ? Error{} : r.error();
  }
  /// Replaces line `line` (1-based) of a text file.
  void replace_line(const fs::path& file, int line, const std::string& text) {
    std::istringstream in(read_text(file));
    std::string out, l;
    for (int n = 1; std::getline(in, l); ++n) out += (n == line ? text : l) + "\n";
    write_text(file, out);
  }

  TempDir tmp_;
  fs::path rec_ = tmp_ / "rec";
};

TEST_F(RecordingTest, RoundTripKeepsFramesCalibrationAndGroundTruth) {
  TempDir t;
  auto calib = StereoCalibration::rectified_rig(32, 24, 30.0, 16.0, 12.0, 0.15);
  calib.T_imu_cam0 = cv::Matx44d(0, 0, 1, 0.01, -1, 0, 0, 0.02, 0, -1, 0, 0.03, 0, 0, 0, 1);
  {
    auto w = RecordingWriter::create(t / "r", calib);
    ASSERT_TRUE(w.ok()) << w.error().message;
    cv::Mat img = test::textured_image(32, 24, 7);
    ASSERT_TRUE(w->add_frame(100, img, img).ok());
    ASSERT_TRUE(w->add_frame(200, img, img).ok());
    EXPECT_FALSE(w->add_frame(200, img, img).ok()) << "a repeated timestamp must be refused";
    ASSERT_TRUE(w->add_imu({50, {0.1, -0.2, 0.3}, {0.0, 0.0, 9.81}}).ok());
    ASSERT_TRUE(w->add_gt_pose({100, {1, 2, 3}, {1, 0, 0, 0}}).ok());
    ASSERT_TRUE(w->add_gt_disparity(100, cv::Mat(24, 32, CV_16UC1, cv::Scalar(256 * 5))).ok());
    ASSERT_TRUE(w->add_gt_objects(R"({"t": 100, "frame": 0, "objects": []})").ok());
    ASSERT_TRUE(w->close().ok());
  }
  auto r = RecordingReader::open(t / "r");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->frame_count(), 2u);
  EXPECT_EQ(r->frame(1).t, 200);
  EXPECT_TRUE(r->calibration().rectified);
  EXPECT_NEAR(r->calibration().baseline_m(), 0.15, 1e-12);
  ASSERT_TRUE(r->calibration().T_imu_cam0.has_value());
  EXPECT_DOUBLE_EQ((*r->calibration().T_imu_cam0)(0, 3), 0.01);
  ASSERT_EQ(r->imu().size(), 1u);
  EXPECT_DOUBLE_EQ(r->imu()[0].gyro[1], -0.2);
  EXPECT_DOUBLE_EQ(r->imu()[0].accel[2], 9.81);
  ASSERT_EQ(r->gt_poses().size(), 1u);
  EXPECT_DOUBLE_EQ(r->gt_poses()[0].p[2], 3.0);
  ASSERT_EQ(r->gt_objects().size(), 1u);
  auto frame = r->load_frame(0);
  ASSERT_TRUE(frame.ok());
  EXPECT_EQ(cv::norm(frame->left, test::textured_image(32, 24, 7), cv::NORM_INF), 0.0);
  auto disp = r->load_gt_disparity(0);
  ASSERT_TRUE(disp.ok());
  EXPECT_EQ(disp->at<std::uint16_t>(3, 3), 256 * 5);
  auto none = r->load_gt_disparity(1);
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->empty());
}

TEST_F(RecordingTest, WriterRefusesANonEmptyFolder) {
  auto calib = StereoCalibration::rectified_rig(32, 24, 30.0, 16.0, 12.0, 0.15);
  auto w = RecordingWriter::create(rec_, calib);
  ASSERT_FALSE(w.ok());
  EXPECT_THAT(w.error().message, HasSubstr(rec_.string()));
}

TEST_F(RecordingTest, MissingImageNamesTheFileAndTheIndexLine) {
  const auto first = RecordingReader::open(rec_)->frame(1).cam1;
  fs::remove(first);
  const Error e = open_error();
  EXPECT_THAT(e.message, HasSubstr(first.string()));
  EXPECT_THAT(e.message, HasSubstr("missing"));
  EXPECT_THAT(e.message, HasSubstr("cam1/data.csv:3"));
}

TEST_F(RecordingTest, UnreadableImageIsNamed) {
  const auto file = RecordingReader::open(rec_)->frame(0).cam0;
  write_text(file, "this is not a png");
  const Error e = open_error();
  EXPECT_THAT(e.message, HasSubstr(file.string()));
  EXPECT_THAT(e.message, HasSubstr("not a PNG"));
}

TEST_F(RecordingTest, TruncatedPngIsNamed) {
  const auto file = RecordingReader::open(rec_)->frame(2).cam0;
  const std::string bytes = read_text(file);
  write_text(file, bytes.substr(0, bytes.size() / 2));
  const Error e = open_error();
  EXPECT_THAT(e.message, HasSubstr(file.string()));
  EXPECT_THAT(e.message, HasSubstr("truncated PNG"));
}

TEST_F(RecordingTest, CorruptPngDataIsCaughtWhenDecoding) {
  // Intact signature, header and IEND, but garbage in the image data: only decoding finds it.
  const auto file = RecordingReader::open(rec_)->frame(1).cam0;
  std::string bytes = read_text(file);
  for (std::size_t i = 40; i + 12 < bytes.size(); ++i) bytes[i] = static_cast<char>(0x5a);
  write_text(file, bytes);
  auto r = RecordingReader::open(rec_);
  ASSERT_TRUE(r.ok()) << r.error().message;
  auto f = r->load_frame(1);
  ASSERT_FALSE(f.ok());
  EXPECT_THAT(f.error().message, HasSubstr(file.string()));
}

TEST_F(RecordingTest, ImageOfTheWrongSizeIsNamed) {
  const auto file = RecordingReader::open(rec_)->frame(0).cam1;
  cv::imwrite(file.string(), test::textured_image(40, 30, 3));
  const Error e = open_error();
  EXPECT_THAT(e.message, HasSubstr(file.string()));
  EXPECT_THAT(e.message, HasSubstr("40x30"));
}

TEST_F(RecordingTest, TimestampMismatchBetweenCamerasNamesCam1AndLine) {
  const fs::path csv = rec_ / "cam1" / "data.csv";
  const auto entry = RecordingReader::open(rec_)->frame(1);
  fs::copy_file(entry.cam1, rec_ / "cam1" / "data" / "1066666668.png");
  replace_line(csv, 3, "1066666668,1066666668.png");
  const Error e = open_error();
  EXPECT_THAT(e.message, HasSubstr(csv.string() + ":3"));
  EXPECT_THAT(e.message, HasSubstr("cam0/cam1 timestamp mismatch"));
}

TEST_F(RecordingTest, DifferentFrameCountsAreAMismatch) {
  const fs::path csv = rec_ / "cam1" / "data.csv";
  replace_line(csv, 4, "");
  const Error e = open_error();
  EXPECT_THAT(e.message, HasSubstr(csv.string()));
  EXPECT_THAT(e.message, HasSubstr("mismatch"));
}

TEST_F(RecordingTest, UnsortedTimestampsNameFileAndLine) {
  const fs::path csv = rec_ / "cam0" / "data.csv";
  const std::string text = read_text(csv);
  std::istringstream in(text);
  std::string header, a, b, c;
  std::getline(in, header);
  std::getline(in, a);
  std::getline(in, b);
  std::getline(in, c);
  write_text(csv, header + "\n" + b + "\n" + a + "\n" + c + "\n");
  const Error e = open_error();
  EXPECT_THAT(e.message, HasSubstr(csv.string() + ":3"));
  EXPECT_THAT(e.message, HasSubstr("unsorted"));
}

TEST_F(RecordingTest, DuplicateTimestampsNameFileAndLine) {
  const fs::path csv = rec_ / "cam0" / "data.csv";
  const auto f0 = RecordingReader::open(rec_)->frame(0);
  replace_line(csv, 3, std::to_string(f0.t) + "," + f0.cam0.filename().string());
  const Error e = open_error();
  EXPECT_THAT(e.message, HasSubstr(csv.string() + ":3"));
  EXPECT_THAT(e.message, HasSubstr("duplicate timestamp"));
}

TEST_F(RecordingTest, MalformedRowsNameFileAndLine) {
  for (const std::string bad :
       {"1066666667", "1066666667,a.png,extra", "10x6,a.png", "-5,a.png", "1066666667,../x.png"}) {
    const fs::path rec = tmp_ / ("r" + std::to_string(std::hash<std::string>{}(bad)));
    test::write_small_recording(rec);
    const fs::path file = rec / "cam0" / "data.csv";
    replace_line(file, 3, bad);
    auto r = RecordingReader::open(rec);
    ASSERT_FALSE(r.ok()) << "accepted row '" << bad << "'";
    EXPECT_THAT(r.error().message, HasSubstr(file.string() + ":3: malformed row")) << bad;
  }
}

TEST_F(RecordingTest, MalformedImuRowNamesFileAndLine) {
  fs::create_directories(rec_ / "imu0");
  const fs::path csv = rec_ / "imu0" / "data.csv";
  write_text(csv,
             "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
             "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n"
             "1000,0,0,0,0,0,9.8\n"
             "2000,0,0,zero,0,0,9.8\n");
  const Error e = open_error();
  EXPECT_THAT(e.message, HasSubstr(csv.string() + ":3"));
}

TEST_F(RecordingTest, CalibrationSyntaxErrorNamesTheFile) {
  const fs::path calib = rec_ / "calib.yaml";
  write_text(calib, "%YAML:1.0\n---\nimage_width: 64\nimage_height: [48\nK0: !!opencv-matrix\n");
  const Error e = open_error();
  EXPECT_THAT(e.message, HasSubstr(calib.string() + ":5: "));
}

TEST_F(RecordingTest, IncompleteCalibrationNamesTheMissingKey) {
  const fs::path calib = rec_ / "calib.yaml";
  std::string text = read_text(calib);
  const auto pos = text.find("K1:");
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, 3, "K9:");
  write_text(calib, text);
  const Error e = open_error();
  EXPECT_THAT(e.message, HasSubstr(calib.string()));
  EXPECT_THAT(e.message, HasSubstr("'K1' is missing"));
}

TEST_F(RecordingTest, InconsistentRectifiedCalibrationIsRefused) {
  // Rectified images cannot have distortion. Edited by hand: the writer validates and would refuse it.
  std::string text = read_text(rec_ / "calib.yaml");
  const auto pos = text.find("D0:");
  const auto data = text.find("0.", text.find("data: [", pos));
  text.replace(data, 2, "0.1");
  write_text(rec_ / "calib.yaml", text);
  const Error e = open_error();
  EXPECT_THAT(e.message, HasSubstr("calib.yaml"));
  EXPECT_THAT(e.message, HasSubstr("D0"));
}

TEST_F(RecordingTest, MissingCalibrationAndFolderAreNamed) {
  fs::remove(rec_ / "calib.yaml");
  EXPECT_THAT(open_error().message, HasSubstr((rec_ / "calib.yaml").string()));
  auto r = RecordingReader::open(tmp_ / "nowhere");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().message, HasSubstr("nowhere"));
}

TEST_F(RecordingTest, MalformedObjectsLineNamesFileAndLine) {
  fs::create_directories(rec_ / "gt");
  write_text(rec_ / "gt" / "objects.jsonl", "{\"t\": 1}\n{\"t\": 2,\n");
  const Error e = open_error();
  EXPECT_THAT(e.message, HasSubstr((rec_ / "gt" / "objects.jsonl").string() + ":2"));
}

}  // namespace
}  // namespace sov::recording
