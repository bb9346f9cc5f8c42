// sov-eval-scene on tiny simulated recordings: the truth itself as the detections scores perfectly,
// a degraded copy of it scores worse by what was taken away, and bad input exits 2 with a message
// naming the file and line.

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "sov/scene/scene_frame.h"
#include "test_support.h"

namespace sov::eval {
namespace {

namespace fs = std::filesystem;

std::string tool() {
  return (test::bin_dir() / "sov-eval-scene").string();
}

/// The `key: value` lines of the tool's output.
std::map<std::string, std::string> figures(const std::string& out) {
  std::map<std::string, std::string> m;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    const auto colon = line.find(": ");
    if (colon != std::string::npos && line.rfind("  ", 0) != 0)
      m[line.substr(0, colon)] = line.substr(colon + 2);
  }
  return m;
}

std::vector<std::string> lines_of(const fs::path& file) {
  std::istringstream in(test::read_text(file));
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

void write_lines(const fs::path& file, const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  test::write_text(file, text);
}

/// A 3-frame 320x180 recording of the scenario and the scene log a perfect segmentation gives.
class SovEvalScene : public ::testing::Test {
 protected:
  void make(const std::string& scenario, int seed) {
    scenario_ = scenario;
    seed_ = seed;
    const auto sim = test::run_command(
        (test::bin_dir() / "sov-sim").string() + " --scenario " + scenario + " --seed " +
            std::to_string(seed) + " --frames 3 --width 320 --height 180 --threads 1 --out " + rec().string(),
        tmp_.path());
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
    const auto w = test::run_command(
        tool() + " --recording " + rec().string() + " --write-truth-log " + truth_log().string(),
        tmp_.path());
    ASSERT_EQ(w.exit_code, 0) << w.err;
    ASSERT_EQ(lines_of(truth_log()).size(), 3u);
  }
  test::RunResult score(const fs::path& log, const std::string& extra = "") {
    return test::run_command(
        tool() + " --recording " + rec().string() + " --scene-log " + log.string() + " " + extra,
        tmp_.path());
  }
  std::string truth_flags() const {
    return "--labels-dir " + (rec() / "gt" / "labels").string() + " --scenario " + scenario_ + " --seed " +
           std::to_string(seed_);
  }
  fs::path rec() const { return tmp_ / "rec"; }
  fs::path truth_log() const { return tmp_ / "truth.jsonl"; }

  test::TempDir tmp_;
  std::string scenario_;
  int seed_ = 0;
};

/// 1 where there is something to score, n/a where the frames hold none of it.
::testing::Matcher<std::string> perfect_or_none() {
  return ::testing::AnyOf(::testing::StartsWith("1.0000"), ::testing::StartsWith("n/a"));
}

void expect_perfect(const std::map<std::string, std::string>& f) {
  EXPECT_THAT(f.at("ground.frames_with_plane"), ::testing::StartsWith("100.00 %"));
  EXPECT_THAT(f.at("ground.angle_error_deg"), ::testing::StartsWith("mean 0.000 p95 0.000 max 0.000"));
  EXPECT_THAT(f.at("ground.height_error_m"), ::testing::StartsWith("mean 0.0000 p95 0.0000 max 0.0000"));
  EXPECT_THAT(f.at("ground.pixel_iou"), ::testing::StartsWith("1.0000"));
  EXPECT_THAT(f.at("ground.pixel_iou_frame_mean"), ::testing::StartsWith("1.0000"));
  for (const char* key :
       {"obstacles.precision", "obstacles.recall", "obstacles.wall_class", "obstacles.head_height_recall",
        "obstacles.dynamic", "negatives.precision", "negatives.recall", "negatives.strict_recall"}) {
    EXPECT_THAT(f.at(key), perfect_or_none()) << key;
  }
  EXPECT_THAT(f.at("obstacles.recall"), ::testing::EndsWith("fn 0)"));
  EXPECT_THAT(f.at("obstacles.precision"), ::testing::EndsWith("fp 0)"));
  EXPECT_EQ(f.at("identity.switches"), "0");
  EXPECT_THAT(f.at("free_space.success"), ::testing::StartsWith("100.00 %"));
  EXPECT_THAT(f.at("free_space.azimuth_error_deg"), ::testing::StartsWith("mean 0.00"));
}

TEST_F(SovEvalScene, TheTruthAsDetectionsScoresPerfectlyOnAStreet) {
  ASSERT_NO_FATAL_FAILURE(make("street", 1));
  const auto r = score(truth_log(), truth_flags());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto f = figures(r.out);
  expect_perfect(f);
  EXPECT_EQ(f.at("min_pixels"), "31 (GT objects with fewer pixels in the VOI are don't care)");
  EXPECT_THAT(f.at("obstacles.recall"), ::testing::StartsWith("1.0000")) << "the street has obstacles";
  EXPECT_THAT(f.at("obstacles.precision"), ::testing::StartsWith("1.0000"));
  EXPECT_THAT(f.at("obstacles.wall_class"), ::testing::StartsWith("1.0000"));
}

TEST_F(SovEvalScene, TheTruthAsDetectionsScoresPerfectlyOnHolesAndDropoffs) {
  ASSERT_NO_FATAL_FAILURE(make("holes_and_dropoffs", 2));
  const auto r = score(truth_log(), truth_flags());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto f = figures(r.out);
  expect_perfect(f);
  EXPECT_THAT(f.at("negatives.recall"), ::testing::StartsWith("1.0000")) << "a deep hole in view";
  EXPECT_THAT(f.at("negatives.precision"), ::testing::StartsWith("1.0000"));
  EXPECT_THAT(f.at("negatives.strict_recall"), ::testing::StartsWith("1.0000"));
}

TEST_F(SovEvalScene, ADegradedLogScoresWorseByWhatWasTakenAway) {
  ASSERT_NO_FATAL_FAILURE(make("street", 1));
  std::vector<std::string> lines = lines_of(truth_log());
  auto f1 = scene::parse_scene_frame(lines[1]);
  auto f2 = scene::parse_scene_frame(lines[2]);
  ASSERT_TRUE(f1.ok() && f2.ok());
  ASSERT_FALSE(f1->objects.empty());
  ASSERT_TRUE(f2->free_space.has_value());
  f1->objects.clear();
  f2->ground.reset();
  f2->free_space.reset();
  f2->stages_ms = {{"disparity", 10.0}, {"segmentation", 4.5}};
  lines[1] = scene::to_json_line(*f1);
  lines[2] = scene::to_json_line(*f2);
  write_lines(tmp_ / "degraded.jsonl", lines);
  const auto r = score(tmp_ / "degraded.jsonl", "--scenario street --seed 1 --per-frame");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto f = figures(r.out);
  EXPECT_THAT(f.at("ground.frames_with_plane"), ::testing::StartsWith("66.67 % (2 of 3"));
  EXPECT_THAT(f.at("obstacles.recall"), ::testing::Not(::testing::StartsWith("1.0000")));
  EXPECT_THAT(f.at("obstacles.precision"), ::testing::StartsWith("1.0000"));
  EXPECT_THAT(f.at("free_space.success"), ::testing::StartsWith("66.67 %"));
  EXPECT_EQ(f.at("ground.pixel_iou"), "n/a (needs --labels-dir)");
  EXPECT_THAT(f.at("stage_ms.segmentation"), ::testing::StartsWith("median 4.50 p95 4.50 (over 1 frames)"));
  EXPECT_THAT(r.out, ::testing::HasSubstr("missed")) << "--per-frame lists the misses";
}

/// The number of `--per-frame` frame lines whose free-space verdict after `label` is "ok".
int per_frame_ok(const std::string& out, const std::string& label) {
  std::istringstream in(out);
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    const auto at = line.rfind("frame ", 0) == 0 ? line.find(label) : std::string::npos;
    if (at != std::string::npos && line.compare(at + label.size(), 2, "ok") == 0) ++n;
  }
  return n;
}

TEST_F(SovEvalScene, PerFrameFreeSpaceVerdictsAddUpToTheFigures) {
  // Each frame's line gives the verdict free_space.success counts (pits deeper than 0.2 m block),
  // then the every-pit-blocks one of free_space.success_all_pits: a frame listed as failed is one
  // the headline figure counts as failed.
  ASSERT_NO_FATAL_FAILURE(make("holes_and_dropoffs", 2));
  std::vector<std::string> lines = lines_of(truth_log());
  auto f0 = scene::parse_scene_frame(lines[0]);
  ASSERT_TRUE(f0.ok());
  f0->free_space.reset();
  lines[0] = scene::to_json_line(*f0);
  write_lines(tmp_ / "no_direction.jsonl", lines);
  const auto r = score(tmp_ / "no_direction.jsonl", "--scenario holes_and_dropoffs --seed 2 --per-frame");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto f = figures(r.out);
  EXPECT_THAT(
      f.at("free_space.success"),
      ::testing::HasSubstr("(" + std::to_string(per_frame_ok(r.out, " free space ")) + " of 3 frames"));
  EXPECT_THAT(f.at("free_space.success_all_pits"),
              ::testing::HasSubstr("(" + std::to_string(per_frame_ok(r.out, " all pits ")) + " of 3 frames"));
  EXPECT_EQ(per_frame_ok(r.out, " free space "), 2) << "the frame without a direction fails";
}

TEST_F(SovEvalScene, BadInputExitsTwoNamingTheFileAndLine) {
  ASSERT_NO_FATAL_FAILURE(make("street", 1));
  std::vector<std::string> lines = lines_of(truth_log());

  auto r = score(tmp_ / "absent.jsonl");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("absent.jsonl"));

  std::vector<std::string> bad = lines;
  bad[1] = "{\"t\": 1";
  write_lines(tmp_ / "bad.jsonl", bad);
  r = score(tmp_ / "bad.jsonl");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("bad.jsonl:2: "));

  auto f0 = scene::parse_scene_frame(lines[0]);
  ASSERT_TRUE(f0.ok());
  f0->t += 1;
  bad = lines;
  bad[0] = scene::to_json_line(*f0);
  write_lines(tmp_ / "unknown.jsonl", bad);
  r = score(tmp_ / "unknown.jsonl");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("unknown.jsonl:1: "));
  EXPECT_THAT(r.err, ::testing::HasSubstr("not in the recording"));

  fs::create_directories(tmp_ / "nolabels");
  r = score(truth_log(), "--labels-dir " + (tmp_ / "nolabels").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("nolabels/"));

  r = score(truth_log(), "--scenario street");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("--seed"));

  r = score(truth_log(), "--scenario street --seed 2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("do not reproduce"));

  r = test::run_command(
      tool() + " --recording " + (tmp_ / "norec").string() + " --scene-log " + truth_log().string(),
      tmp_.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::HasSubstr("norec"));
}

}  // namespace
}  // namespace sov::eval
