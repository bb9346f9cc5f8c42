// sov-dataset: converts the public data sets of ../shared/data into recordings (FORMATS.md).

#include <filesystem>
#include <iostream>

#include "sov/common/cli.h"
#include "sov/datasets/import.h"

namespace fs = std::filesystem;
using namespace sov;

namespace {

int convert_all(const fs::path& data, const fs::path& out) {
  struct Job {
    datasets::Kind kind;
    fs::path source;
    std::string frame;
    std::string name;
  };
  std::vector<Job> jobs;
  for (auto [kind, folder] : {std::pair{datasets::Kind::kKitti2015, "kitti2015"},
                              std::pair{datasets::Kind::kKitti2012, "kitti2012"}}) {
    for (const std::string& id : datasets::kitti_frames_with_gt(data / folder, kind)) {
      jobs.push_back({kind, data / folder, id, std::string(folder) + "_" + id});
    }
  }
  std::error_code ec;
  if (fs::is_directory(data / "middlebury", ec)) {
    for (const auto& e : fs::directory_iterator(data / "middlebury")) {
      if (e.is_directory())
        jobs.push_back(
            {datasets::Kind::kMiddlebury, e.path(), "", "middlebury_" + e.path().filename().string()});
    }
  }
  if (fs::is_directory(data / "sequence_kitti_odometry_06", ec)) {
    jobs.push_back(
        {datasets::Kind::kKittiOdometry, data / "sequence_kitti_odometry_06", "", "kitti_odometry_06"});
  }
  if (jobs.empty()) {
    std::cerr << "sov-dataset: " << data << ": no known data set folders\n";
    return cli::kUsageExit;
  }
  for (const Job& j : jobs) {
    const fs::path rec = out / j.name;
    if (auto s = datasets::import_dataset({j.kind, j.source, j.frame, rec, -1}); !s) {
      std::cerr << "sov-dataset: " << s.error().message << "\n";
      return cli::kUsageExit;
    }
    std::cout << rec.string() << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cli::Parser p(
      "sov-dataset", "--kind KIND --src DIR --out REC [--frame ID] | --all DATA --out DIR",
      "Converts a KITTI stereo 2012/2015 frame, a Middlebury scene or a KITTI odometry sequence into a\n"
      "recording with its ground truth (gt/disparity, gt/poses.csv). --all converts every known\n"
      "folder of DATA (such as ../shared/data) into recordings under DIR and prints their paths.");
  p.set_positionals("", 0, 0);
  p.add_option("--kind", "KIND", "kitti2015 | kitti2012 | middlebury | kitti-odometry");
  p.add_option("--src", "DIR", "the data set folder (Middlebury: the scene's folder)");
  p.add_option("--frame", "ID", "KITTI stereo frame id, e.g. 000000");
  p.add_option("--max-frames", "N", "KITTI odometry: the first N frames");
  p.add_option("--all", "DATA", "convert every known data set under DATA");
  p.add_option("--out", "PATH", "the recording (or, with --all, the folder of recordings) to create");
  if (auto code = p.parse_or_exit_code(argc, argv)) return *code;
  if (!p.value("--out")) {
    std::cerr << "sov-dataset: --out is required\n";
    return cli::kUsageExit;
  }
  if (auto all = p.value("--all")) return convert_all(*all, *p.value("--out"));
  if (!p.value("--kind") || !p.value("--src")) {
    std::cerr << "sov-dataset: --kind and --src are required (or --all)\n";
    return cli::kUsageExit;
  }
  auto kind = datasets::parse_kind(*p.value("--kind"));
  if (!kind) {
    std::cerr << "sov-dataset: " << kind.error().message << "\n";
    return cli::kUsageExit;
  }
  auto max_frames = p.int_value("--max-frames", 1, 1'000'000);
  if (!max_frames) {
    std::cerr << max_frames.error().message << "\n";
    return cli::kUsageExit;
  }
  datasets::ImportRequest req{*kind, *p.value("--src"), p.value("--frame").value_or(""), *p.value("--out"),
                              max_frames->has_value() ? static_cast<int>(**max_frames) : -1};
  if (auto s = datasets::import_dataset(req); !s) {
    std::cerr << "sov-dataset: " << s.error().message << "\n";
    return cli::kUsageExit;
  }
  return 0;
}
