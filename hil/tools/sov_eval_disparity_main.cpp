// sov-eval-disparity: KITTI D1-all of a replay's disparity maps against a recording's gt/disparity.

#include <cstdio>
#include <filesystem>
#include <iostream>

#include <opencv2/imgcodecs.hpp>

#include "sov/common/cli.h"
#include "sov/eval/disparity_metrics.h"
#include "sov/recording/recording.h"

namespace fs = std::filesystem;
using namespace sov;

int main(int argc, char** argv) {
  cli::Parser p(
      "sov-eval-disparity", "REC DISPARITY_DIR",
      "Scores the disparity maps DISPARITY_DIR/<t>.png (uint16, disparity * 256) of a replay of REC\n"
      "against REC/gt/disparity: KITTI D1-all (error > 3 px and > 5 %) after the devkit's background\n"
      "interpolation, per frame and over all ground-truth pixels. Exit 2 on a bad input.");
  p.set_positionals("REC and DISPARITY_DIR", 2, 2);
  if (auto code = p.parse_or_exit_code(argc, argv)) return *code;
  auto rec = recording::RecordingReader::open(p.positionals()[0]);
  if (!rec) {
    std::cerr << "sov-eval-disparity: " << rec.error().message << "\n";
    return cli::kUsageExit;
  }
  const fs::path est_dir = p.positionals()[1];
  eval::DisparityScore total;
  double d1_sum = 0;
  int frames = 0;
  for (std::size_t i = 0; i < rec->frame_count(); ++i) {
    auto gt = rec->load_gt_disparity(i);
    if (!gt) {
      std::cerr << "sov-eval-disparity: " << gt.error().message << "\n";
      return cli::kUsageExit;
    }
    if (gt->empty()) continue;
    const fs::path est_file = est_dir / (std::to_string(rec->frame(i).t) + ".png");
    cv::Mat est = cv::imread(est_file.string(), cv::IMREAD_UNCHANGED);
    if (est.empty() || est.type() != CV_16UC1 || est.size() != gt->size()) {
      std::cerr << "sov-eval-disparity: " << est_file.string()
                << ": missing, or not a uint16 map of the image size\n";
      return cli::kUsageExit;
    }
    const auto s = eval::score_disparity(eval::decode_disparity_u16(*gt), eval::decode_disparity_u16(est));
    std::printf("frame %lld  D1-all %.2f %%  EPE %.2f px  density %.1f %%  (%lld gt px)\n",
                static_cast<long long>(rec->frame(i).t), 100 * s.d1(), s.mean_abs_error, 100 * s.density(),
                s.gt_pixels);
    total.gt_pixels += s.gt_pixels;
    total.bad_pixels += s.bad_pixels;
    total.est_pixels += s.est_pixels;
    d1_sum += s.d1();
    ++frames;
  }
  if (frames == 0) {
    std::cerr << "sov-eval-disparity: " << p.positionals()[0] << ": no frame has gt/disparity\n";
    return cli::kUsageExit;
  }
  std::printf("D1-all %.2f %% over %d frames (mean of frames %.2f %%), density %.1f %%\n", 100 * total.d1(),
              frames, 100 * d1_sum / frames, 100 * total.density());
  return 0;
}
