#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sov/audio/wav_file.h"
#include "sov/belt/protocol.hpp"
#include "sov/datasets/import.h"
#include "sov/eval/disparity_metrics.h"
#include "sov/replay/replay.h"
#include "sov/scene/scene_frame.h"
#include "test_support.h"

namespace sov::replay {
namespace {

namespace fs = std::filesystem;
using test::TempDir;
using ::testing::HasSubstr;

std::string sovd() {
  return (test::bin_dir() / "sovd").string();
}

std::vector<std::string> lines_of(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::size_t files_in(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return 0;
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(SovdReplay, WritesASceneLineAndAFullResolutionDisparityMapPerFrame) {
  TempDir tmp;
  test::write_small_recording(tmp / "rec", 3, 96, 64);
  const auto r =
      test::run_command(sovd() + " replay " + (tmp / "rec").string() + " --scene-log " +
                            (tmp / "scene.jsonl").string() + " --disparity-dir " + (tmp / "disp").string(),
                        tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(tmp / "scene.jsonl");
  ASSERT_EQ(lines.size(), 3u);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    auto f = scene::parse_scene_frame(lines[i]);
    ASSERT_TRUE(f.ok()) << f.error().message;
    EXPECT_EQ(f->frame, static_cast<std::int64_t>(i));
    EXPECT_EQ(f->t, 1'000'000'000LL + static_cast<std::int64_t>(i) * 66'666'667LL);
    ASSERT_EQ(f->stages_ms.size(), 6u);
    EXPECT_EQ(f->stages_ms[5].first, "segmentation");
    EXPECT_EQ(f->stages_ms[1].first, "disparity");
    EXPECT_GT(f->stages_ms[1].second, 0.0);
    const cv::Mat d =
        cv::imread((tmp / "disp" / (std::to_string(f->t) + ".png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(d.type(), CV_16UC1);
    EXPECT_EQ(d.size(), cv::Size(96, 64));
    // The right image is the left shifted by 4 px: the matched disparity is 4 (stored * 256).
    cv::Mat valid = d > 0;
    ASSERT_GT(cv::countNonZero(valid), 0);
    EXPECT_NEAR(cv::mean(d, valid)[0] / 256.0, 4.0, 0.25);
  }
  EXPECT_FALSE(fs::exists(tmp / "scene.jsonl.partial")) << "no temporary file is left behind";
}

/// A small simulated recording (320x180) of `frames` frames in tmp/rec.
test::RunResult simulate_boxes_and_poles(const TempDir& tmp, int frames) {
  return test::run_command((test::bin_dir() / "sov-sim").string() +
                               " --scenario boxes_and_poles --seed 3 --frames " + std::to_string(frames) +
                               " --width 320 --height 180 --out " + (tmp / "rec").string(),
                           tmp.path());
}

TEST(SovdReplay, WritesOneLabelImagePerFrameWithTheGroundOfASimulatedStreet) {
  TempDir tmp;
  const auto sim = simulate_boxes_and_poles(tmp, 3);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const auto r =
      test::run_command(sovd() + " replay " + (tmp / "rec").string() + " --scene-log " +
                            (tmp / "scene.jsonl").string() + " --labels-dir " + (tmp / "labels").string(),
                        tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(tmp / "scene.jsonl");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(files_in(tmp / "labels"), 3u);
  for (const std::string& line : lines) {
    auto f = scene::parse_scene_frame(line);
    ASSERT_TRUE(f.ok()) << f.error().message;
    ASSERT_TRUE(f->ground.has_value()) << "the simulated ground is found on every frame";
    EXPECT_NEAR(f->ground->camera_height_m, 1.6, 0.1);
    const cv::Mat labels =
        cv::imread((tmp / "labels" / (std::to_string(f->t) + ".png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(labels.type(), CV_16UC1);
    EXPECT_EQ(labels.size(), cv::Size(320, 180));
    const cv::Mat truth = cv::imread(
        (tmp / "rec" / "gt" / "labels" / (std::to_string(f->t) + ".png")).string(), cv::IMREAD_UNCHANGED);
    // The bottom rows see the ground within 5 m: labelled ground where the truth says ground, with
    // an IoU of at least 0.8 (measured 0.85-0.91; the foot of a box within the ground band, 15-30 cm,
    // is the main difference).
    const cv::Rect bottom(0, 150, 320, 30);
    const cv::Mat ours = labels(bottom) == 65535, theirs = truth(bottom) == 65535;
    EXPECT_GT(cv::countNonZero(ours & theirs), 0.9 * cv::countNonZero(theirs));
    EXPECT_GT(cv::countNonZero(ours & theirs), 0.8 * cv::countNonZero(ours | theirs));
  }
}

TEST(SovdReplay, AudioWavIsSampleAccurateWithTheSceneTimestampsAndDeterministic) {
  TempDir tmp;
  const auto sim = simulate_boxes_and_poles(tmp, 4);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  std::vector<std::string> bytes;
  for (const char* name : {"a.wav", "b.wav"}) {
    const auto r =
        test::run_command(sovd() + " replay " + (tmp / "rec").string() + " --scene-log " +
                              (tmp / "scene.jsonl").string() + " --audio-wav " + (tmp / name).string(),
                          tmp.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::ifstream in(tmp / name, std::ios::binary);
    bytes.emplace_back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  EXPECT_EQ(bytes[0], bytes[1]) << "the same recording gives the same samples";
  auto wav = audio::read_wav(tmp / "a.wav");
  ASSERT_TRUE(wav.ok()) << wav.error().message;
  EXPECT_EQ(wav->sample_rate, 48000);
  EXPECT_EQ(wav->channels, 2);
  std::vector<TimestampNs> t;
  bool any_object = false;
  for (const std::string& line : lines_of(tmp / "scene.jsonl")) {
    auto f = scene::parse_scene_frame(line);
    ASSERT_TRUE(f.ok());
    t.push_back(f->t);
    any_object = any_object || !f->objects.empty();
  }
  ASSERT_EQ(t.size(), 4u);
  // The last frame sounds for one frame interval: the file ends at sample (t3 - t0) + (t3 - t2).
  const auto samples = [](TimestampNs dt) { return (dt * 48000 + 500'000'000) / 1'000'000'000; };
  const std::int64_t last = samples(t[3] - t[0]);
  EXPECT_EQ(static_cast<std::int64_t>(wav->frames()), last + samples(t[3] - t[2]));
  float peak = 0;
  for (float v : wav->samples) peak = std::max(peak, std::abs(v));
  if (any_object) {
    EXPECT_GT(peak, 0.f);
  }
}

TEST(SovdReplay, MaxFramesStopsEarly) {
  TempDir tmp;
  test::write_small_recording(tmp / "rec", 3);
  const auto r = test::run_command(sovd() + " replay " + (tmp / "rec").string() +
                                       " --max-frames 2 --scene-log " + (tmp / "s.jsonl").string(),
                                   tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(lines_of(tmp / "s.jsonl").size(), 2u);
}

TEST(SovdReplay, OneOpenCvThreadGivesTheSameDisparityAsEveryCore) {
  // --threads 1 is how scripts/instruction-count.sh counts; it must not change what the pipeline says.
  TempDir tmp;
  test::write_small_recording(tmp / "rec", 2);
  for (const char* threads : {"", " --threads 1"}) {
    const auto dir = tmp / (*threads ? "one" : "all");
    const auto r = test::run_command(
        sovd() + " replay " + (tmp / "rec").string() + threads + " --disparity-dir " + dir.string(),
        tmp.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(tmp / "all")) {
    const std::string name = entry.path().filename().string();
    const cv::Mat all = cv::imread(entry.path().string(), cv::IMREAD_UNCHANGED);
    const cv::Mat one = cv::imread((tmp / "one" / name).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(all.empty()) << name;
    ASSERT_EQ(all.size(), one.size()) << name;
    EXPECT_EQ(cv::countNonZero(all != one), 0) << name;
    ++compared;
  }
  EXPECT_EQ(compared, 2);
}

TEST(SovdReplay, OneOpenCvThreadGivesTheSameScenesAndLabelsAsEveryCore) {
  // The segmentation runs passes side by side on the cores (parallel_chunks.h side_by_side): the
  // scenes and labels must be those of one thread. 7 frames: the cold start's 5 and warm ones.
  TempDir tmp;
  ASSERT_EQ(simulate_boxes_and_poles(tmp, 7).exit_code, 0);
  for (const char* threads : {"", " --threads 1"}) {
    const auto dir = tmp / (*threads ? "one" : "all");
    const auto r =
        test::run_command(sovd() + " replay " + (tmp / "rec").string() + threads + " --scene-log " +
                              (dir / "scene.jsonl").string() + " --labels-dir " + dir.string(),
                          tmp.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  // The stage times (and the health they set) differ from run to run.
  const auto untimed = [](const fs::path& file) {
    std::vector<std::string> out;
    for (const std::string& line : lines_of(file)) out.push_back(line.substr(0, line.find(",\"stages_ms\"")));
    return out;
  };
  const auto one = untimed(tmp / "one" / "scene.jsonl");
  EXPECT_EQ(one.size(), 7u);
  EXPECT_EQ(untimed(tmp / "all" / "scene.jsonl"), one);
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(tmp / "all")) {
    if (entry.path().extension() != ".png") continue;
    const cv::Mat all = cv::imread(entry.path().string(), cv::IMREAD_UNCHANGED);
    const cv::Mat other = cv::imread((tmp / "one" / entry.path().filename()).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(all.empty());
    ASSERT_EQ(all.size(), other.size());
    EXPECT_EQ(cv::countNonZero(all != other), 0) << entry.path().filename();
    ++compared;
  }
  EXPECT_EQ(compared, 7);
}

std::vector<std::uint8_t> from_hex(const std::string& hex) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    out.push_back(static_cast<std::uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  }
  return out;
}

TEST(SovdReplay, BeltLogHasEveryFrameSentWithReplayTimeHeartbeatsAndValidBytes) {
  TempDir tmp;
  constexpr int kFrames = 8;  // 0 .. 467 ms at 15 Hz
  test::write_small_recording(tmp / "rec", kFrames, 96, 64);
  const auto r = test::run_command(
      sovd() + " replay " + (tmp / "rec").string() + " --belt-log " + (tmp / "belt.jsonl").string(),
      tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(tmp / "belt.jsonl");
  std::vector<std::int64_t> scene_t, heartbeat_t;
  int configs = 0;
  std::optional<std::uint16_t> previous_seq;
  for (const std::string& line : lines) {
    const nlohmann::json j = nlohmann::json::parse(line);
    const std::vector<std::uint8_t> bytes = from_hex(j.at("bytes").get<std::string>());
    belt::Message m;
    const auto d = belt::decode(bytes, m);
    ASSERT_TRUE(d.ok()) << line;
    ASSERT_EQ(d.value, bytes.size()) << "one whole frame a line: " << line;
    EXPECT_EQ(m.seq, j.at("seq").get<std::uint16_t>());
    if (previous_seq) {
      EXPECT_EQ(m.seq, static_cast<std::uint16_t>(*previous_seq + 1));
    }
    previous_seq = m.seq;
    const std::string type = j.at("type").get<std::string>();
    const std::int64_t t = j.at("t").get<std::int64_t>();
    if (type == "scene") {
      ASSERT_EQ(m.type, belt::MsgType::kScene);
      EXPECT_EQ(m.scene.object_count, j.at("objects").get<int>());
      EXPECT_EQ(m.scene.capture_time_us, static_cast<std::uint64_t>(t / 1000));
      EXPECT_EQ(m.scene.age_ms, 0) << "replay time: each scene goes out at its capture time";
      EXPECT_TRUE(j.at("alerts").is_array());
      scene_t.push_back(t);
    } else if (type == "heartbeat") {
      ASSERT_EQ(m.type, belt::MsgType::kHeartbeat);
      heartbeat_t.push_back(t);
    } else {
      ASSERT_EQ(type, "config");
      ASSERT_EQ(m.type, belt::MsgType::kConfig);
      ++configs;
    }
  }
  ASSERT_EQ(scene_t.size(), static_cast<std::size_t>(kFrames)) << "15 Hz scenes pass the 15 Hz limit";
  for (int i = 0; i < kFrames; ++i) EXPECT_EQ(scene_t[i], 1'000'000'000LL + i * 66'666'667LL);
  // Heartbeats every 200 ms of replay time, from the first frame; the unanswered Config is retried
  // once within the recording (at 250 ms).
  EXPECT_EQ(heartbeat_t, (std::vector<std::int64_t>{1'000'000'000LL, 1'200'000'000LL, 1'400'000'000LL}));
  EXPECT_EQ(configs, 2);
  for (const auto& e : fs::directory_iterator(tmp.path())) {
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos)
        << "left behind: " << e.path();
  }
}

TEST(SovdReplay, BeltSpecDrivesALiveLinkPacedToTheRecording) {
  TempDir tmp;
  test::write_small_recording(tmp / "rec", 3, 96, 64);
  const auto r = test::run_command(sovd() + " replay " + (tmp / "rec").string() + " --belt fake", tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("transport=fake state=up"));
  EXPECT_THAT(r.err, HasSubstr("scenes_submitted=3 "));
  EXPECT_THAT(r.err, ::testing::Not(HasSubstr("heartbeats_sent=0 ")));
  const auto bad =
      test::run_command(sovd() + " replay " + (tmp / "rec").string() + " --belt nonsense:x", tmp.path());
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_THAT(bad.err, HasSubstr("nonsense:x"));
}

TEST(SovdReplay, UsageErrorsExitTwoAndHelpExitsZero) {
  TempDir tmp;
  EXPECT_EQ(test::run_command(sovd() + " replay", tmp.path()).exit_code, 2);
  EXPECT_EQ(test::run_command(sovd() + " replay x --no-such-flag", tmp.path()).exit_code, 2);
  EXPECT_EQ(test::run_command(sovd() + " replay x --max-frames many", tmp.path()).exit_code, 2);
  EXPECT_EQ(test::run_command(sovd() + " replay x --threads 0", tmp.path()).exit_code, 2);
  EXPECT_EQ(test::run_command(sovd() + " frobnicate", tmp.path()).exit_code, 2);
  const auto help = test::run_command(sovd() + " replay --help", tmp.path());
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.out, HasSubstr("--disparity-dir"));
}

/// Each kind of bad recording: exit 2, a message naming the file, and no output left behind.
struct BadRecording {
  const char* name;
  void (*spoil)(const fs::path& rec);
  const char* file_in_message;  // relative to the recording
};

void PrintTo(const BadRecording& b, std::ostream* os) {
  *os << b.name;
}

void write(const fs::path& f, const std::string& s) {
  test::write_text(f, s);
}
std::string first_image(const fs::path& rec, const char* cam) {
  auto lines = lines_of(rec / cam / "data.csv");
  return lines[1].substr(lines[1].find(',') + 1);
}

const BadRecording kBad[] = {
    {"missing_image", [](const fs::path& r) { fs::remove(r / "cam0" / "data" / first_image(r, "cam0")); },
     "cam0/data/"},
    {"unreadable_image",
     [](const fs::path& r) { write(r / "cam1" / "data" / first_image(r, "cam1"), "garbage"); }, "cam1/data/"},
    {"truncated_png",
     [](const fs::path& r) {
       const fs::path f = r / "cam0" / "data" / first_image(r, "cam0");
       const std::string bytes = test::read_text(f);
       write(f, bytes.substr(0, bytes.size() - 20));
     },
     "cam0/data/"},
    {"timestamp_mismatch",
     [](const fs::path& r) {
       auto lines = lines_of(r / "cam1" / "data.csv");
       const std::string name = lines[2].substr(lines[2].find(',') + 1);
       lines[2] = "1066666668," + name;
       std::string text;
       for (auto& l : lines) text += l + "\n";
       write(r / "cam1" / "data.csv", text);
     },
     "cam1/data.csv:3"},
    {"unsorted",
     [](const fs::path& r) {
       auto lines = lines_of(r / "cam0" / "data.csv");
       std::swap(lines[1], lines[2]);
       std::string text;
       for (auto& l : lines) text += l + "\n";
       write(r / "cam0" / "data.csv", text);
     },
     "cam0/data.csv:3"},
    {"duplicate",
     [](const fs::path& r) {
       auto lines = lines_of(r / "cam0" / "data.csv");
       lines[2] = lines[1];
       std::string text;
       for (auto& l : lines) text += l + "\n";
       write(r / "cam0" / "data.csv", text);
     },
     "cam0/data.csv:3"},
    {"malformed_row",
     [](const fs::path& r) { std::ofstream(r / "cam0" / "data.csv", std::ios::app) << "12;oops\n"; },
     "cam0/data.csv:5"},
    {"bad_calib", [](const fs::path& r) { write(r / "calib.yaml", "%YAML:1.0\n---\nimage_width: [\n"); },
     "calib.yaml"},
    {"incomplete_calib",
     [](const fs::path& r) {
       std::string t = test::read_text(r / "calib.yaml");
       write(r / "calib.yaml", t.substr(0, t.find("R:")));
     },
     "calib.yaml"},
};

class SovdReplayBadRecording : public ::testing::TestWithParam<BadRecording> {};

TEST_P(SovdReplayBadRecording, ExitsTwoNamingTheFileAndLeavesNoOutput) {
  TempDir tmp;
  const fs::path rec = tmp / "rec";
  test::write_small_recording(rec, 3);
  GetParam().spoil(rec);
  const auto r =
      test::run_command(sovd() + " replay " + rec.string() + " --scene-log " +
                            (tmp / "scene.jsonl").string() + " --disparity-dir " + (tmp / "disp").string(),
                        tmp.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr((rec / GetParam().file_in_message).string()));
  EXPECT_FALSE(fs::exists(tmp / "scene.jsonl"));
  EXPECT_EQ(files_in(tmp / "disp"), 0u);
}

INSTANTIATE_TEST_SUITE_P(AllKinds, SovdReplayBadRecording, ::testing::ValuesIn(kBad),
                         [](const auto& p) { return std::string(p.param.name); });

TEST(SovdReplay, AFrameThatFailsToDecodeMidwayRemovesWhatWasWritten) {
  TempDir tmp;
  const fs::path rec = tmp / "rec";
  test::write_small_recording(rec, 3);
  auto lines = lines_of(rec / "cam0" / "data.csv");
  const fs::path third = rec / "cam0" / "data" / lines[3].substr(lines[3].find(',') + 1);
  std::string bytes = test::read_text(third);
  for (std::size_t i = 40; i + 12 < bytes.size(); ++i) bytes[i] = 'Z';  // structure intact, data garbage
  test::write_text(third, bytes);
  const auto r = test::run_command(
      sovd() + " replay " + rec.string() + " --scene-log " + (tmp / "scene.jsonl").string() +
          " --disparity-dir " + (tmp / "disp").string() + " --fused-depth-dir " + (tmp / "fused").string() +
          " --trajectory " + (tmp / "traj.txt").string(),
      tmp.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(third.string()));
  EXPECT_FALSE(fs::exists(tmp / "scene.jsonl"));
  EXPECT_FALSE(fs::exists(tmp / "traj.txt"));
  EXPECT_EQ(files_in(tmp / "disp"), 0u) << "maps of the frames before the bad one are removed too";
  EXPECT_FALSE(fs::exists(tmp / "fused")) << "a folder the replay made is removed with its maps";
  for (const auto& e : fs::directory_iterator(tmp.path())) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "rec" || name == "stdout.txt" || name == "stderr.txt") << "left behind: " << name;
  }
}

TEST(SovdReplay, WritesOneTumLinePerFrameWithTheFirstFrameAsTheWorld) {
  TempDir tmp;
  test::write_small_recording(tmp / "rec", 3, 96, 64);
  const auto r = test::run_command(
      sovd() + " replay " + (tmp / "rec").string() + " --trajectory " + (tmp / "traj.txt").string(),
      tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(tmp / "traj.txt");
  ASSERT_EQ(lines.size(), 3u);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::istringstream in(lines[i]);
    std::string t;
    double v[7];
    in >> t;
    for (double& x : v) in >> x;
    ASSERT_FALSE(in.fail()) << lines[i];
    std::string rest;
    EXPECT_FALSE(in >> rest) << "eight fields: " << lines[i];
    // Seconds with all nine digits of the nanosecond timestamp.
    const std::int64_t ns = 1'000'000'000LL + static_cast<std::int64_t>(i) * 66'666'667LL;
    EXPECT_EQ(t, std::to_string(ns / 1'000'000'000) + "." +
                     std::to_string(ns % 1'000'000'000 + 1'000'000'000).substr(1));
    EXPECT_NEAR(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6], 1.0, 1e-6) << "a unit quaternion";
    if (i == 0) {
      EXPECT_EQ(lines[0].substr(t.size()),
                " 0.000000000 0.000000000 0.000000000 0.000000000 0.000000000 0.000000000 1.000000000");
    }
  }
}

/// The acceptance figure: the disparity stage on real KITTI 2015 and 2012 frames, D1-all
/// after background interpolation at most 7.5 % on each (issue 3's target).
TEST(SovdReplayKitti, D1AllOfEachKittiFrameWithGroundTruth) {
  const fs::path data = test::shared_data_dir();
  if (!fs::is_directory(data / "kitti2015"))
    GTEST_SKIP() << "no " << data << "/kitti2015: real-data check skipped";
  TempDir tmp;
  for (auto [kind, folder] : {std::pair{datasets::Kind::kKitti2015, "kitti2015"},
                              std::pair{datasets::Kind::kKitti2012, "kitti2012"}}) {
    for (const std::string& id : datasets::kitti_frames_with_gt(data / folder, kind)) {
      const fs::path rec = tmp / (std::string(folder) + id);
      ASSERT_TRUE(datasets::import_dataset({kind, data / folder, id, rec, -1}).ok());
      ReplayOptions opt;
      opt.recording = rec;
      opt.disparity_dir = tmp / (std::string(folder) + id + ".disp");
      cv::Mat estimate;
      auto summary = run_replay(opt, [&](const pipeline::StereoFrame&, const pipeline::PipelineOutput& out) {
        estimate = out.disparity.disparity.clone();
      });
      ASSERT_TRUE(summary.ok()) << summary.error().message;
      const cv::Mat gt = cv::imread((rec / "gt" / "disparity" / "0.png").string(), cv::IMREAD_UNCHANGED);
      // Score what was written (the uint16 PNG), as the benchmark does.
      const cv::Mat written = cv::imread((*opt.disparity_dir / "0.png").string(), cv::IMREAD_UNCHANGED);
      ASSERT_FALSE(written.empty());
      const auto score =
          eval::score_disparity(eval::decode_disparity_u16(gt), eval::decode_disparity_u16(written));
      std::printf("%s %s: D1-all %.2f %%, density %.1f %%\n", folder, id.c_str(), 100 * score.d1(),
                  100 * score.density());
      EXPECT_LE(score.d1(), 0.075) << folder << " " << id;
    }
  }
}

TEST(SovDataset, ConvertsEveryMiddleburyScene) {
  const fs::path data = test::shared_data_dir() / "middlebury";
  if (!fs::is_directory(data)) GTEST_SKIP() << "no " << data << ": skipped";
  TempDir tmp;
  for (const char* scene : {"cones", "tsukuba", "Motorcycle_2014Q"}) {
    const fs::path rec = tmp / scene;
    auto s = datasets::import_dataset({datasets::Kind::kMiddlebury, data / scene, "", rec, -1});
    ASSERT_TRUE(s.ok()) << s.error().message;
    auto reader = recording::RecordingReader::open(rec);
    ASSERT_TRUE(reader.ok()) << reader.error().message;
    auto gt = reader->load_gt_disparity(0);
    ASSERT_TRUE(gt.ok());
    ASSERT_FALSE(gt->empty());
    double max_disp = 0;
    cv::minMaxLoc(eval::decode_disparity_u16(*gt), nullptr, &max_disp);
    // README ranges: cones up to 55 px, tsukuba 15, Motorcycle 63.
    EXPECT_GT(max_disp, 10.0) << scene;
    EXPECT_LT(max_disp, 80.0) << scene;
  }
}

TEST(SovDataset, ConvertsTheKittiOdometryClipWithPoses) {
  const fs::path data = test::shared_data_dir() / "sequence_kitti_odometry_06";
  if (!fs::is_directory(data)) GTEST_SKIP() << "no " << data << ": skipped";
  TempDir tmp;
  ASSERT_TRUE(datasets::import_dataset({datasets::Kind::kKittiOdometry, data, "", tmp / "odo", 5}).ok());
  auto reader = recording::RecordingReader::open(tmp / "odo");
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  EXPECT_EQ(reader->frame_count(), 5u);
  ASSERT_EQ(reader->gt_poses().size(), 5u);
  EXPECT_NEAR(reader->calibration().baseline_m(), 0.5372, 1e-3);
  EXPECT_GT(reader->gt_poses()[4].p[2], 2.0) << "the car drives forward about 1.2 m a frame";
}

}  // namespace
}  // namespace sov::replay
