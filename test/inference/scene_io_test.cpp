#include "ris/inference/scene_io.h"

#include <gtest/gtest.h>

#include <fstream>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::inference {
namespace {

using test::TempDir;

std::filesystem::path write(const TempDir& dir, const std::string& name, const std::string& text) {
  const auto path = dir.path() / name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(SceneIo, ReadsJsonArraysAndObjects) {
  TempDir dir;
  const auto scene = read_scene(write(dir, "s.json", R"([{"label": "cup", "features": [20, 80], "position": [0.1, 0.2, 0]},
                                                          {"features": [79, 18]}])"),
                                2);
  ASSERT_EQ(scene.size(), 2u);
  EXPECT_EQ(scene[0].label, "cup");
  EXPECT_EQ(scene[0].features, Eigen::Vector2d(20, 80));
  ASSERT_TRUE(scene[0].position);
  EXPECT_EQ(*scene[0].position, Eigen::Vector3d(0.1, 0.2, 0));
  EXPECT_EQ(scene[1].label, "object 1");
  EXPECT_FALSE(scene[1].position);
  EXPECT_EQ(read_scene(write(dir, "o.json", R"({"objects": [{"label": "pen", "features": [1, 2]}]})"), 2)[0].label, "pen");
}

TEST(SceneIo, ReadsCsvWithQuotesCrlfAHeaderAndComments) {
  TempDir dir;
  const auto scene = read_scene(write(dir, "s.csv", "label,x,y\r\n# a comment\r\n\"cup, red\",20,80\r\npen,79,18,0.4,-0.2,0\r\n"), 2);
  ASSERT_EQ(scene.size(), 2u);
  EXPECT_EQ(scene[0].label, "cup, red");
  EXPECT_EQ(scene[0].features, Eigen::Vector2d(20, 80));
  EXPECT_FALSE(scene[0].position);
  ASSERT_TRUE(scene[1].position);
  EXPECT_EQ(*scene[1].position, Eigen::Vector3d(0.4, -0.2, 0));
}

TEST(SceneIo, BadScenesNameTheFileTheLineAndTheValue) {
  TempDir dir;
  RIS_EXPECT_THROW_MSG(read_scene(write(dir, "a.csv", "cup,1.5abc,2\n"), 2), InputError, "a.csv", "line 1", "'1.5abc'");
  RIS_EXPECT_THROW_MSG(read_scene(write(dir, "b.csv", "cup,nan,2\n"), 2), InputError, "'nan'", "finite");
  RIS_EXPECT_THROW_MSG(read_scene(write(dir, "c.csv", "cup,1\n"), 2), InputError, "2 fields", "label + 2 features");
  RIS_EXPECT_THROW_MSG(read_scene(write(dir, "d.csv", "\"cup,1,2\n"), 2), InputError, "never closed");
  RIS_EXPECT_THROW_MSG(read_scene(write(dir, "e.json", R"([{"features": [1]}])"), 2), InputError, "object 0", "1 features");
  RIS_EXPECT_THROW_MSG(read_scene(write(dir, "f.json", R"([{"features": [1, 2], "position": [1]}])"), 2), InputError,
                       "position needs 3 values");
  RIS_EXPECT_THROW_MSG(read_scene(write(dir, "g.json", R"([{"features": [1, "x"]}])"), 2), InputError, "'x'");
  RIS_EXPECT_THROW_MSG(read_scene(write(dir, "h.json", "{not json"), 2), InputError, "h.json", "not valid JSON");
  RIS_EXPECT_THROW_MSG(read_scene(dir.path() / "missing.csv", 2), InputError, "missing.csv");
}

}  // namespace
}  // namespace ris::inference
