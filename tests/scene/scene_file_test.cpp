#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "sov/scene/scene_file.h"

namespace sov::scene {
namespace {

namespace fs = std::filesystem;

fs::path temp_file(const std::string& name) {
  return fs::path(::testing::TempDir()) / name;
}

TEST(SceneFile, ReadsEveryFrameAndSkipsBlankLines) {
  const fs::path file = temp_file("scene_file_ok.jsonl");
  SceneFrame a;
  a.t = 10;
  a.frame = 0;
  SceneFrame b;
  b.t = 20;
  b.frame = 1;
  b.objects.push_back(SceneObject{});
  {
    std::ofstream out(file);
    out << to_json_line(a) << "\n\n" << to_json_line(b) << "\n";
  }
  auto frames = read_scene_file(file);
  ASSERT_TRUE(frames.ok()) << frames.error().message;
  ASSERT_EQ(frames->size(), 2u);
  EXPECT_EQ((*frames)[0].t, 10);
  EXPECT_EQ((*frames)[1].objects.size(), 1u);
  fs::remove(file);
}

TEST(SceneFile, ABadLineIsNamedAndAMissingFileIsNotFound) {
  const fs::path file = temp_file("scene_file_bad.jsonl");
  {
    std::ofstream out(file);
    out << to_json_line(SceneFrame{}) << "\n{\"t\": \"soon\"}\n";
  }
  auto bad = read_scene_file(file);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::kInvalidInput);
  EXPECT_NE(bad.error().message.find(file.string() + ":2: "), std::string::npos) << bad.error().message;
  fs::remove(file);
  auto missing = read_scene_file(file);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
}

}  // namespace
}  // namespace sov::scene
