// sov-sim-bench: render time per frame and end-to-end frames per second of sov-sim at 1280x720.

#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "sov/sim/simulator.h"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  sov::sim::SimOptions o;
  o.frames = argc > 1 ? std::atoi(argv[1]) : 30;
  if (o.frames < 1) o.frames = 30;
  o.out = fs::temp_directory_path() / ("sov-sim-bench-" + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(o.out, ec);
  sov::sim::SimStats stats;
  const sov::Status s = sov::sim::write_recording(o, &stats);
  fs::remove_all(o.out, ec);
  if (!s) {
    std::fprintf(stderr, "sov-sim-bench: %s\n", s.error().message.c_str());
    return 1;
  }
  std::printf("scenario %s, %d frames at %dx%d\n", o.scenario.c_str(), o.frames, o.width, o.height);
  std::printf("render (both views): %.1f ms/frame\n", stats.render_ms_per_frame);
  std::printf("ground truth:        %.1f ms/frame\n", stats.gt_ms_per_frame);
  std::printf("end to end:          %.2f fps (%.2f s, PNG files included)\n", o.frames / stats.total_s,
              stats.total_s);
  return 0;
}
