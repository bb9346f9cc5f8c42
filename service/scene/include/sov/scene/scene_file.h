#pragma once
// \brief A file of scene frames, one JSON line each (a replay's scene log or a recording's
// gt/objects.jsonl: the same layout, FORMATS.md "Scene frame"), read whole.

#include <filesystem>
#include <vector>

#include "sov/common/result.h"
#include "sov/scene/scene_frame.h"

namespace sov::scene {

/// \brief Every frame of the file in order; blank lines are skipped. kNotFound when it cannot be
/// opened, kInvalidInput naming `file:line` for a line that is not a scene frame.
Result<std::vector<SceneFrame>> read_scene_file(const std::filesystem::path& file);

}  // namespace sov::scene
