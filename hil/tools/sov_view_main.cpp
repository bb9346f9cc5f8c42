// sov-view: pictures a person can look at, from a replay: for each frame the left image with the
// detections of the scene log, and the disparity map in colour; plus an overview sheet.

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sov/common/cli.h"
#include "sov/recording/recording.h"
#include "sov/scene/scene_frame.h"

namespace fs = std::filesystem;
using namespace sov;

namespace {

/// White text with a dark outline, readable on sky and on asphalt.
void label(cv::Mat& img, const std::string& text, cv::Point at, double scale,
           cv::Scalar colour = {255, 255, 255}) {
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 4, cv::LINE_AA);
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

cv::Mat colour_disparity(const cv::Mat& u16, int max_disparity) {
  cv::Mat d8, colour;
  u16.convertTo(d8, CV_8U, 255.0 / (256.0 * max_disparity));
  cv::applyColorMap(d8, colour, cv::COLORMAP_TURBO);
  colour.setTo(cv::Scalar(0, 0, 0), u16 == 0);
  return colour;
}

cv::Scalar class_colour(const scene::SceneObject& o) {
  if (o.object_class == scene::ObjectClass::kNegative) return {0, 0, 255};
  if (o.object_class == scene::ObjectClass::kWall) return {255, 128, 0};
  if (o.head_height) return {255, 0, 255};
  if (o.dynamic) return {0, 255, 255};
  return {0, 255, 0};
}

cv::Mat render(const cv::Mat& left_in, const cv::Mat& disparity_u16, const scene::SceneFrame* frame,
               int max_disp) {
  cv::Mat left;
  if (left_in.channels() == 1)
    cv::cvtColor(left_in, left, cv::COLOR_GRAY2BGR);
  else
    left = left_in.clone();
  cv::Mat disp = disparity_u16.empty() ? cv::Mat(left.size(), CV_8UC3, cv::Scalar(40, 40, 40))
                                       : colour_disparity(disparity_u16, max_disp);
  const double scale = left.cols / 1280.0 + 0.3;
  if (frame) {
    for (const auto& o : frame->objects) {
      cv::rectangle(left, cv::Point2d(o.bbox[0], o.bbox[1]), cv::Point2d(o.bbox[2], o.bbox[3]),
                    class_colour(o), 2);
      char text[96];
      std::snprintf(text, sizeof text, "#%d %s %.1fm %+.0fdeg", o.id,
                    std::string(scene::to_string(o.object_class)).c_str(), o.distance_m, o.azimuth_deg);
      label(left, text,
            cv::Point(static_cast<int>(o.bbox[0]), static_cast<int>(std::max(12.0, o.bbox[1] - 4))),
            0.5 * scale, class_colour(o));
    }
    std::string status =
        "frame " + std::to_string(frame->frame) + "  health " + std::string(to_string(frame->health));
    for (const auto& [name, ms] : frame->stages_ms) {
      char buf[48];
      std::snprintf(buf, sizeof buf, "  %s %.1f ms", name.c_str(), ms);
      status += buf;
    }
    label(left, status, {8, static_cast<int>(24 * scale)}, 0.6 * scale);
  }
  label(disp, "disparity (none: black)", {8, static_cast<int>(24 * scale)}, 0.6 * scale);
  cv::Mat out;
  cv::vconcat(left, disp, out);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  cli::Parser p(
      "sov-view", "REC --scene-log FILE --disparity-dir DIR --out DIR",
      "Draws each replayed frame (left image with the scene log's detections above the disparity map)\n"
      "into DIR/<t>.png and an overview sheet of up to 6 frames into DIR/overview.png.");
  p.set_positionals("REC", 1, 1);
  p.add_option("--scene-log", "FILE", "scene log of the replay");
  p.add_option("--disparity-dir", "DIR", "disparity maps of the replay");
  p.add_option("--out", "DIR", "where to write the pictures");
  p.add_option("--max-disparity", "PX", "disparity shown as the top colour (default 128)");
  if (auto code = p.parse_or_exit_code(argc, argv)) return *code;
  if (!p.value("--out")) {
    std::cerr << "sov-view: --out is required\n";
    return cli::kUsageExit;
  }
  auto max_disp = p.int_value("--max-disparity", 1, 1024);
  if (!max_disp) {
    std::cerr << max_disp.error().message << "\n";
    return cli::kUsageExit;
  }
  auto rec = recording::RecordingReader::open(p.positionals()[0]);
  if (!rec) {
    std::cerr << "sov-view: " << rec.error().message << "\n";
    return cli::kUsageExit;
  }
  std::map<TimestampNs, scene::SceneFrame> frames;
  if (auto log = p.value("--scene-log")) {
    std::ifstream in(*log);
    if (!in) {
      std::cerr << "sov-view: " << *log << ": unreadable\n";
      return cli::kUsageExit;
    }
    int n = 0;
    for (std::string line; std::getline(in, line);) {
      ++n;
      auto f = scene::parse_scene_frame(line);
      if (!f) {
        std::cerr << "sov-view: " << *log << ":" << n << ": " << f.error().message << "\n";
        return cli::kUsageExit;
      }
      frames[f->t] = *f;
    }
  }
  const fs::path out = *p.value("--out");
  fs::create_directories(out);
  std::vector<cv::Mat> sheet;
  const std::size_t n = rec->frame_count();
  const std::size_t step = std::max<std::size_t>(1, n / 6);
  for (std::size_t i = 0; i < n; ++i) {
    auto images = rec->load_frame(i);
    if (!images) {
      std::cerr << "sov-view: " << images.error().message << "\n";
      return cli::kUsageExit;
    }
    cv::Mat disp;
    if (auto dir = p.value("--disparity-dir")) {
      disp =
          cv::imread((fs::path(*dir) / (std::to_string(images->t) + ".png")).string(), cv::IMREAD_UNCHANGED);
    }
    auto it = frames.find(images->t);
    cv::Mat pic =
        render(images->left, disp, it == frames.end() ? nullptr : &it->second, max_disp->value_or(128));
    cv::imwrite((out / (std::to_string(images->t) + ".png")).string(), pic);
    if (i % step == 0 && sheet.size() < 6) {
      cv::Mat small;
      cv::resize(pic, small, cv::Size(640, pic.rows * 640 / pic.cols), 0, 0, cv::INTER_AREA);
      sheet.push_back(small);
    }
  }
  while (sheet.size() % 3 != 0)
    sheet.push_back(cv::Mat(sheet[0].size(), sheet[0].type(), cv::Scalar(0, 0, 0)));
  std::vector<cv::Mat> rows;
  for (std::size_t i = 0; i < sheet.size(); i += 3) {
    cv::Mat row;
    cv::hconcat(std::vector<cv::Mat>(sheet.begin() + i, sheet.begin() + i + 3), row);
    rows.push_back(row);
  }
  cv::Mat overview;
  cv::vconcat(rows, overview);
  cv::imwrite((out / "overview.png").string(), overview);
  std::cout << (out / "overview.png").string() << "\n";
  return 0;
}
