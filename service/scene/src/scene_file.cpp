#include "sov/scene/scene_file.h"

#include <fstream>
#include <string>

namespace sov::scene {

Result<std::vector<SceneFrame>> read_scene_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return make_error(ErrorCode::kNotFound, file.string() + ": cannot open");
  std::vector<SceneFrame> frames;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    auto f = parse_scene_frame(text);
    if (!f) {
      return make_error(ErrorCode::kInvalidInput,
                        file.string() + ":" + std::to_string(line) + ": " + f.error().message);
    }
    frames.push_back(std::move(*f));
  }
  return frames;
}

}  // namespace sov::scene
