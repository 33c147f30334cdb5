#include "ris/execution/action_library.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "ris/core/error.h"
#include "trajectories.h"
#include "support/test_util.h"

namespace ris::execution {
namespace {


Generalization line(Eigen::Index features) {
  Eigen::MatrixXd means = Eigen::MatrixXd::Zero(2, features);
  means.row(1).setOnes();
  return Generalization({0.0, 1.0}, means, 2.0);
}

TEST(ActionLibrary, KeepsOneWayOfMeasuring) {
  const ActionLibrary files({"x", "y", "z"}, "");
  EXPECT_NO_THROW(files.check_sensor("", "a.json"));
  EXPECT_NO_THROW(files.check_sensor("camera", "a.json"));  // taught from files: the sensor is unknown, any joins
  const ActionLibrary truth({"x", "y", "z"}, "ground-truth");
  EXPECT_NO_THROW(truth.check_sensor("ground-truth", "t.json"));
  RIS_EXPECT_THROW_MSG(truth.check_sensor("", "t.json"), InputError, "'t.json'", "ground-truth sensor",
                       "come from files");
  RIS_EXPECT_THROW_MSG(truth.check_sensor("camera", "t.json"), InputError, "with the camera");
  // Watching and executing: the library's sensor unless told; execution must measure what the actions measured.
  EXPECT_EQ(files.sensor_for(std::nullopt, true), "ground-truth");
  EXPECT_EQ(ActionLibrary({"x", "y", "z"}, "camera").sensor_for(std::nullopt, true), "camera");
  EXPECT_EQ(truth.sensor_for(std::string("camera"), false), "camera");
  RIS_EXPECT_THROW_MSG(truth.sensor_for(std::string("camera"), true), InputError, "--sensor ground-truth");
}

TEST(ActionLibrary, TheArmExecutesThePositionOfAColoredAction) {
  EXPECT_EQ(ActionLibrary::default_features(3), (std::vector<std::string>{"x", "y", "z"}));
  EXPECT_EQ(ActionLibrary::default_features(4), (std::vector<std::string>{"x", "y", "z", "red"}));
  RIS_EXPECT_THROW_MSG(ActionLibrary::default_features(2), InputError, "2 features", "name them");
  ActionLibrary painted(ActionLibrary::default_features(4), "ground-truth");
  EXPECT_TRUE(painted.has_color());
  painted.add("paint", line(4));
  const Generalization g = painted.executable("paint");
  EXPECT_EQ(g.features(), 3);
  EXPECT_EQ(g.means(), painted.get("paint").means().leftCols(3));
  EXPECT_EQ(g.mean_duration_s(), 2.0);
  ActionLibrary plain(ActionLibrary::default_features(3));
  EXPECT_FALSE(plain.has_color());
  plain.add("push", line(3));
  EXPECT_EQ(plain.executable("push").means(), plain.get("push").means());
  RIS_EXPECT_THROW_MSG(plain.executable("lift"), InputError, "'lift'");
}

TEST(ActionLibrary, RecognizesByEffectsAndSurvivesSaveAndLoad) {
  std::mt19937_64 rng(8);
  ActionLibrary lib({"x", "y", "z"});
  std::vector<FeatureTrajectory> circles, lines;
  for (int i = 0; i < 5; ++i) {
    circles.push_back(circle(5.0 + 0.2 * i, 20, 0.08, 2, 0.002, rng));
    FeatureTrajectory l = circle(4.0, 20, 0.0, 1, 0.002, rng);
    for (Eigen::Index k = 0; k < l.values.rows(); ++k) l.values(k, 0) += 0.2 * double(k) / double(l.values.rows() - 1);
    lines.push_back(l);
  }
  lib.teach("wax", circles);
  lib.teach("push", lines);
  const auto ranking = lib.recognize(circle(6.0, 15, 0.08, 2, 0.003, rng));
  ASSERT_EQ(ranking.size(), 2u);
  EXPECT_EQ(ranking[0].name, "wax");
  EXPECT_LT(ranking[0].discrepancy, ranking[1].discrepancy);
  const test::TempDir dir;
  lib.save(dir / "actions.json");
  const ActionLibrary back = ActionLibrary::load(dir / "actions.json");
  EXPECT_EQ(back.names(), lib.names());
  EXPECT_EQ(back.recognize(lines[0])[0].name, "push");
  RIS_EXPECT_THROW_MSG(lib.get("lift"), InputError, "'lift'", "wax, push");
  RIS_EXPECT_THROW_MSG(ActionLibrary().recognize(lines[0]), InputError, "empty");
  std::ofstream(dir / "bad.json") << "{not json";
  RIS_EXPECT_THROW_MSG(ActionLibrary::load(dir / "bad.json"), InputError, "bad.json");
  RIS_EXPECT_THROW_MSG(ActionLibrary::load(dir / "missing.json"), InputError, "missing.json");
}

TEST(ActionLibraryFile, ANewFileTakesTheRepetitionsFeaturesAndAnExistingOneKeepsItsOwn) {
  const test::TempDir dir;
  const auto path = dir / "actions.json";
  std::mt19937_64 rng(3);
  std::vector<FeatureTrajectory> reps;
  for (int k = 0; k < 3; ++k) reps.push_back(circle(4.0, 10.0, 0.1, 1, 0.002, rng));
  {
    LibraryFile file(path, {}, "");
    EXPECT_FALSE(file.exists());
    EXPECT_TRUE(file.wants_color(true)) << "demonstrated into default features: with the colour";
    EXPECT_FALSE(file.wants_color(false)) << "files bring their own features";
    RIS_EXPECT_THROW_MSG(file.teach("circle", {}), InputError, "no repetitions", "circle");
    EXPECT_FALSE(std::filesystem::exists(path));
    const ActionLibrary& lib = file.teach("circle", reps);
    EXPECT_EQ(lib.features(), (std::vector<std::string>{"x", "y", "z"}));
    EXPECT_TRUE(file.exists());
  }
  EXPECT_EQ(LibraryFile(dir / "new.json", {"x", "y", "z", "red"}, "").wants_color(false), true);
  EXPECT_EQ(LibraryFile(dir / "new.json", {"x", "y", "z"}, "").wants_color(true), false);
  // The file as saved: another action joins it, on its features; other features or another sensor are refused.
  LibraryFile again(path, {}, "");
  ASSERT_TRUE(again.exists());
  EXPECT_FALSE(again.wants_color(true));
  EXPECT_EQ(again.teach("loop", reps).names(), (std::vector<std::string>{"circle", "loop"}));
  EXPECT_EQ(ActionLibrary::load(path).names(), (std::vector<std::string>{"circle", "loop"}));
  RIS_EXPECT_THROW_MSG(LibraryFile(path, {"x", "y"}, ""), InputError, "features x,y differ", "x,y,z");
  const auto measured = dir / "measured.json";
  LibraryFile(measured, {}, "ground-truth").teach("circle", reps);
  RIS_EXPECT_THROW_MSG(LibraryFile(measured, {}, "camera"), InputError, "with the camera");
}

}  // namespace
}  // namespace ris::execution
