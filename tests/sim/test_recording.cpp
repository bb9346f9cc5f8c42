// Recordings: every scenario writes one the reader accepts, determinism, the full-size default,
// scenario content, and the sov-sim command line.

#include <cstdlib>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "sim_test_util.h"
#include "sov/recording/recording.h"
#include "sov/scene/scene_frame.h"

namespace sov::sim {
namespace {

namespace fs = std::filesystem;

TEST(SimRecording, EveryScenarioWritesAReadableRecording) {
  ASSERT_GE(list_scenarios().size(), 6u);
  bool has_default = false;
  std::set<std::string> classes_seen;
  bool head_height_seen = false, dynamic_seen = false;
  for (const ScenarioInfo& s : list_scenarios()) {
    has_default = has_default || s.name == kDefaultScenario;
    EXPECT_FALSE(s.description.empty());
    test::TempDir dir(std::string(s.name));
    const SimOptions o = test::small_options(std::string(s.name), 2, 3, dir.path() / "rec");
    const Status st = write_recording(o);
    ASSERT_TRUE(st) << s.name << ": " << st.error().message;
    auto rec = recording::RecordingReader::open(o.out);
    ASSERT_TRUE(rec) << s.name << ": " << rec.error().message;
    EXPECT_EQ(rec->frame_count(), 3u);
    EXPECT_EQ(rec->gt_poses().size(), 3u);
    ASSERT_EQ(rec->gt_objects().size(), 3u);
    EXPECT_FALSE(rec->imu().empty());
    const auto& calib = rec->calibration();
    EXPECT_TRUE(calib.rectified);
    EXPECT_NEAR(calib.baseline_m(), 0.15, 1e-12);
    EXPECT_NEAR(calib.K0(0, 0), 700.0 * 320 / 1280, 1e-9);
    EXPECT_TRUE(calib.T_imu_cam0.has_value());
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(rec->frame(i).t, frame_timestamp(static_cast<std::int64_t>(i)));
      auto sf = scene::parse_scene_frame(rec->gt_objects()[i]);
      ASSERT_TRUE(sf) << s.name << ": " << sf.error().message;
      EXPECT_EQ(sf->t, rec->frame(i).t);
      EXPECT_TRUE(sf->ground.has_value());
      for (const auto& obj : sf->objects) {
        classes_seen.insert(std::string(scene::to_string(obj.object_class)));
        head_height_seen = head_height_seen || obj.head_height;
        dynamic_seen = dynamic_seen || obj.dynamic;
        EXPECT_LE(obj.bbox[0], obj.bbox[2]);
        EXPECT_GT(obj.distance_m, 0);
      }
      auto depth = rec->load_gt_depth(i);
      ASSERT_TRUE(depth && !depth->empty());
    }
    auto img = rec->load_frame(0);
    ASSERT_TRUE(img);
    EXPECT_EQ(img->left.size(), cv::Size(320, 180));
  }
  EXPECT_TRUE(has_default);
  EXPECT_EQ(classes_seen, (std::set<std::string>{"obstacle", "wall", "negative"}));
  EXPECT_TRUE(head_height_seen);
  EXPECT_TRUE(dynamic_seen);
}

TEST(SimRecording, SameSeedSameBytesOtherSeedOtherContent) {
  test::TempDir dir("det");
  const SimOptions a = test::small_options("street", 5, 3, dir.path() / "a");
  SimOptions b = a, c = a;
  b.out = dir.path() / "b";
  b.threads = 1;  // the thread count must not change a byte
  c.out = dir.path() / "c";
  c.seed = 6;
  ASSERT_TRUE(write_recording(a));
  ASSERT_TRUE(write_recording(b));
  ASSERT_TRUE(write_recording(c));
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a.out)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a.out);
    ASSERT_TRUE(fs::exists(b.out / rel)) << rel;
    EXPECT_EQ(test::read_bytes(e.path()), test::read_bytes(b.out / rel)) << rel;
    ++files;
  }
  EXPECT_GT(files, 15);
  const std::string name = std::to_string(frame_timestamp(0)) + ".png";
  EXPECT_NE(test::read_bytes(a.out / "cam0/data" / name), test::read_bytes(c.out / "cam0/data" / name));
  EXPECT_NE(test::read_bytes(a.out / "gt/objects.jsonl"), test::read_bytes(c.out / "gt/objects.jsonl"));
  EXPECT_NE(test::read_bytes(a.out / "imu0/data.csv"), test::read_bytes(c.out / "imu0/data.csv"));
}

TEST(SimRecording, DefaultSizeIs1280x720) {
  test::TempDir dir("full");
  SimOptions o;
  o.frames = 1;
  o.out = dir.path() / "rec";
  ASSERT_TRUE(write_recording(o));
  auto rec = recording::RecordingReader::open(o.out);
  ASSERT_TRUE(rec);
  EXPECT_EQ(rec->calibration().image_size(), cv::Size(1280, 720));
  const CameraModel cam = CameraModel::for_size(1280, 720);
  EXPECT_GT(cam.hfov_deg(), 80);
  EXPECT_LT(cam.hfov_deg(), 90);
  auto img = rec->load_frame(0);
  ASSERT_TRUE(img);
  EXPECT_EQ(img->left.size(), cv::Size(1280, 720));
}

TEST(SimScenarios, GeometryKeepsItsPromises) {
  WalkInfo walk{4.0, 3.0, 1.3};
  for (const ScenarioInfo& info : list_scenarios()) {
    for (std::uint64_t seed : {1, 2, 3}) {
      auto scene = build_scenario(info.name, seed, walk);
      ASSERT_TRUE(scene);
      for (std::size_t i = 0; i < scene->objects.size(); ++i) {
        const SimObject& o = scene->objects[i];
        EXPECT_EQ(o.id, static_cast<int>(i) + 1);
        for (const Primitive& p : o.parts) {
          Eigen::Vector3d lo, hi;
          p.bounds(&lo, &hi);
          if (o.head_height) {  // lower edge 1.2-1.6 m above the ground
            EXPECT_GE(lo.z(), 1.2 - 1e-9) << info.name;
            EXPECT_LE(lo.z(), 1.6 + 1e-9) << info.name;
          }
          // No static solid on the walker's path before the end of the walk (+1 m).
          if (!o.dynamic() && p.kind != PrimitiveKind::kPit && hi.z() > 0 && lo.z() < 1.9) {
            const bool on_path = lo.x() < 0.45 && hi.x() > -0.45 && lo.y() < walk.end_y_m + 1.0;
            EXPECT_FALSE(on_path) << info.name << " seed " << seed << " object " << o.id << " " << o.label;
          }
        }
      }
    }
  }
  EXPECT_FALSE(build_scenario("no_such_scenario", 1, walk));
}

int run(const std::string& args) {
  const std::string cmd = std::string(SOV_BIN_DIR) + "/sov-sim " + args + " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(SimCli, BadArgumentsExit2) {
  test::TempDir dir("cli");
  const std::string out = (dir.path() / "rec").string();
  EXPECT_EQ(run("--scenario no_such --out " + out), 2);
  EXPECT_EQ(run("--frames abc --out " + out), 2);
  EXPECT_EQ(run("--frames 0 --out " + out), 2);
  EXPECT_EQ(run("--seed -3 --out " + out), 2);
  EXPECT_EQ(run("--width 12x --out " + out), 2);
  EXPECT_EQ(run("--bogus"), 2);
  EXPECT_EQ(run("--frames"), 2);
  EXPECT_EQ(run("--frames 2"), 2);  // no --out
  fs::create_directories(dir.path() / "full");
  std::ofstream(dir.path() / "full" / "x") << "x";
  EXPECT_EQ(run("--frames 1 --width 64 --height 36 --out " + (dir.path() / "full").string()), 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(run("--help"), 0);
  EXPECT_EQ(run("--list"), 0);
  EXPECT_EQ(run("--scenario stairs_down --frames 2 --width 64 --height 36 --out " + out), 0);
  EXPECT_TRUE(recording::RecordingReader::open(out));
}

TEST(SimCli, ListNamesEveryScenario) {
  test::TempDir dir("list");
  const fs::path file = dir.path() / "list.txt";
  ASSERT_EQ(std::system((std::string(SOV_BIN_DIR) + "/sov-sim --list > " + file.string()).c_str()), 0);
  const std::string text = test::read_bytes(file);
  for (const ScenarioInfo& s : list_scenarios()) {
    EXPECT_NE(text.find(std::string(s.name) + " "), std::string::npos) << s.name;
  }
}

}  // namespace
}  // namespace sov::sim
