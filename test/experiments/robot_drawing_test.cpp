#include "ris/experiments/robot_drawing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>

#include "ris/core/error.h"
#include "sim/sim_fixture.h"
#include "support/test_util.h"

namespace ris::experiments {
namespace {

// Runs MuJoCo: no warning may be left behind (sim_fixture.h).
class RobotDrawingWorld : public test::MujocoTest {};

// The drawing figure: the four mental models of Figure 7.2, drawn by the arm, keep their shape within 10 %.
TEST_F(RobotDrawingWorld, TheArmDrawsTheFourMentalModelsWithinTenPercentOfTheirShape) {
  RobotDrawingParams params;
  const RobotDrawingResult r = run_robot_drawing(params);
  ASSERT_EQ(r.queries.size(), 4u);
  for (const auto& q : r.queries) {
    EXPECT_TRUE(q.within) << q.words[0] << " " << q.words[1] << ": relative errors " << q.relative_error.transpose();
    EXPECT_EQ(q.drawn.status, sim::ActionStatus::done);
    EXPECT_EQ(q.drawn.ink.size(), 1u) << "one closed stroke, the pen never lifted";
    std::cout << q.words[0] << " " << q.words[1] << ": worst relative shape difference "
              << 100.0 * q.relative_error.maxCoeff() << " %\n";
  }
  EXPECT_EQ(r.to_json()["within"], 4);
  const test::TempDir dir;
  const auto files = write_robot_drawing_report(r, dir.path());
  EXPECT_EQ(files.size(), 4u * 3u + 2u);
  for (const auto& f : files) EXPECT_TRUE(std::filesystem::exists(f)) << f;
}

// Colouring in: lines `spacing` apart across the outline, back and forth, one stroke for a convex shape and a new
// one wherever a line cuts the outline more than once.
TEST(RobotDrawing, FillStrokesColourTheOutlineInLineByLine) {
  const std::vector<Eigen::Vector2d> square = {{0, 0}, {0.04, 0}, {0.04, 0.04}, {0, 0.04}};
  const auto lines = robot::fill_strokes(square, 0.002);
  ASSERT_EQ(lines.size(), 1u) << "a convex shape is one stroke";
  ASSERT_EQ(lines[0].size(), 2u * 20u) << "20 lines, 2 mm apart, across 4 cm";
  for (std::size_t k = 0; k < lines[0].size(); k += 2) {
    EXPECT_NEAR(lines[0][k].y(), 0.001 + 0.002 * double(k / 2), 1e-12);
    EXPECT_NEAR(std::abs(lines[0][k + 1].x() - lines[0][k].x()), 0.04, 1e-12) << "edge to edge";
    EXPECT_NEAR(lines[0][k].x(), (k / 2) % 2 ? 0.04 : 0.0, 1e-12) << "back and forth";
  }
  // A U: its lower lines cut it once, its arms twice, each arm a stroke of its own.
  const std::vector<Eigen::Vector2d> u = {{0, 0}, {0.03, 0}, {0.03, 0.03}, {0.02, 0.03}, {0.02, 0.01}, {0.01, 0.01}, {0.01, 0.03}, {0, 0.03}};
  const auto strokes = robot::fill_strokes(u, 0.002);
  EXPECT_GT(strokes.size(), 2u);
  // Every line and every way between two lines of a stroke stays in the U: its points and midpoints out of the gap.
  for (const auto& s : strokes)
    for (std::size_t k = 0; k < s.size(); ++k)
      for (const Eigen::Vector2d& p : {s[k], k + 1 < s.size() ? Eigen::Vector2d((s[k] + s[k + 1]) / 2) : s[k]})
        EXPECT_FALSE(p.x() > 0.0100001 && p.x() < 0.0199999 && p.y() > 0.0100001) << "in the U's gap: " << p.transpose();
  EXPECT_TRUE(robot::fill_strokes({{0, 0}, {1, 1}}, 0.002).empty());
  RIS_EXPECT_THROW_MSG(robot::fill_strokes(square, 0.0), InputError, "fill spacing");
  robot::ArmDrawingParams bad;
  bad.fill_spacing_m = -1;
  RIS_EXPECT_THROW_MSG(bad.validate(), InputError, "fill_spacing_m");
}

TEST(RobotDrawing, StrokesMapTheCanvasOntoTheSheetAndBadParamsAreNamed) {
  reconstruction::Reconstruction mental;
  mental.canvas = {100, 50};
  mental.points = {{0, 0}, {99, 0}, {99, 49}};
  const sim::DrawingSheet sheet{0.0, 0.0, 0.2, 0.1};
  const auto s = robot::stroke_on_sheet(mental, sheet);
  ASSERT_EQ(s.size(), 4u);  // closed
  EXPECT_NEAR(s[0].x(), 0.001, 1e-12);   // top-left pixel centre
  EXPECT_NEAR(s[0].y(), 0.099, 1e-12);   // v down → y up
  EXPECT_NEAR(s[1].x(), 0.199, 1e-12);
  EXPECT_NEAR(s[2].y(), 0.001, 1e-12);
  EXPECT_EQ(s[3], s[0]);
  // The pen's half width inside the outline: each corner along its inward bisector, whichever way the outline
  // turns. A square of 20 × 20 px on a 100 px / 0.2 m canvas (2 mm a pixel), inset 1 mm.
  mental.canvas = {100, 100};
  const sim::DrawingSheet square_sheet{0.0, 0.0, 0.2, 0.2};
  for (const bool clockwise : {false, true}) {
    mental.points = {{40, 40}, {60, 40}, {60, 60}, {40, 60}};
    if (clockwise) std::reverse(mental.points.begin(), mental.points.end());
    const auto outline = robot::stroke_on_sheet(mental, square_sheet);
    const auto inset = robot::stroke_on_sheet(mental, square_sheet, 0.001);
    ASSERT_EQ(inset.size(), 5u);
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < 4; ++i) centre += outline[i] / 4;
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_NEAR((outline[i] - inset[i]).norm(), 0.001, 1e-12) << "corner " << i;
      EXPECT_NEAR((outline[i] - centre).norm() - (inset[i] - centre).norm(), 0.001, 1e-12) << "toward the inside";
    }
  }
  RIS_EXPECT_THROW_MSG(robot::stroke_on_sheet(mental, square_sheet, -0.001), InputError, "inset -0.001");
  RobotDrawingParams p;
  p.tolerance = 0;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "tolerance");
  p = {};
  p.predictor = "oracle";
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "oracle");
}

TEST(RobotDrawingParams, JsonRoundTripsAndNamesBadFields) {
  RobotDrawingParams p;
  p.drawing.samples = 60;
  p.drawing.reconstruction.points = 5;
  p.predictor = "basic";
  p.arm.pen_width_m = 0.003;
  p.arm.compensate_pen = false;
  p.arm.sheet.width_m = 0.15;
  p.tolerance = 0.2;
  p.world = "ideal";
  const RobotDrawingParams q = RobotDrawingParams::from_json(p.to_json());
  EXPECT_EQ(q.to_json(), p.to_json());
  EXPECT_EQ(q.drawing.samples, 60);
  EXPECT_EQ(q.drawing.reconstruction.points, 5);
  EXPECT_EQ(q.predictor, "basic");
  EXPECT_FALSE(q.arm.compensate_pen);
  EXPECT_EQ(q.arm.sheet.width_m, 0.15);
  EXPECT_EQ(q.tolerance, 0.2);
  EXPECT_EQ(q.world, "ideal");
  RIS_EXPECT_THROW_MSG(RobotDrawingParams::from_json({{"world", "perfect"}}).validate(), InputError, "perfect");
  RIS_EXPECT_THROW_MSG(RobotDrawingParams::from_json({{"tolerance", "loose"}}), InputError,
                       "robot_drawing.tolerance: expected a number, got 'loose'");
  RIS_EXPECT_THROW_MSG(RobotDrawingParams::from_json({{"arm", {{"pen", 1}}}}), InputError, "robot_drawing.arm.pen",
                       "unknown field 'pen'");
}

}  // namespace
}  // namespace ris::experiments
