#include "ris/sim/world.h"

#include <gtest/gtest.h>

#include <iostream>
#include <opencv2/imgproc.hpp>

#include "ris/core/error.h"
#include "ris/sim/viewer.h"
#include "ris/cloud/io.h"
#include "ris/cloud/segmentation.h"
#include "ris/vision/image_features.h"
#include "sim/sim_fixture.h"
#include "support/test_util.h"

namespace ris::sim {
namespace {

// Runs MuJoCo: no warning may be left behind (sim_fixture.h).
class SimWorldMotion : public test::MujocoTest {};

TEST_F(SimWorldMotion, PointToPointTrajectoriesStayWithinLimitsAndStartAndEndAtRest) {
  const TabletopScene scene;
  const Model model = Model::from_xml(scene.mjcf());
  const Arm arm(model);
  const JointLimits limits = JointLimits::of(arm, 1.0, 3.0);
  Eigen::VectorXd q0(5), q1(5);
  q0 << 0.1, -0.5, 1.0, 0.3, 0.0;
  q1 << -1.2, 0.4, -0.8, 1.0, 2.0;
  const JointTrajectory t = plan_point_to_point(q0, q1, limits, 0.005);
  EXPECT_EQ(t.violation(limits), "");
  EXPECT_LT((t.at(0.0) - q0).norm(), 1e-12);
  EXPECT_LT((t.at(t.duration()) - q1).norm(), 1e-12);
  // The slowest joint (j5, 2 rad) sets the time: peak speed 1.875 Δ/T within 1 rad/s.
  EXPECT_NEAR(t.duration(), 1.875 * 2.0 / 1.0, 0.01);
  const double dt = 0.005;
  EXPECT_LT((t.at(dt) - q0).norm() / dt, 0.01);                     // starts at rest
  EXPECT_LT((t.at(t.duration()) - t.at(t.duration() - dt)).norm() / dt, 0.01);  // ends at rest
  // A hand-made trajectory that is too fast or leaves the range is caught, naming the joint.
  JointTrajectory fast;
  fast.append(0.0, q0);
  fast.append(0.1, q1);
  EXPECT_NE(fast.violation(limits).find("joint 0"), std::string::npos);
  Eigen::VectorXd out = q1;
  out[2] = 3.0;
  RIS_EXPECT_THROW_MSG(plan_point_to_point(q0, out, limits), InputError, "joint 2", "outside");
  RIS_EXPECT_THROW_MSG(fast.append(0.05, q0), InputError, "does not follow");
  const JointTrajectory through = plan_through({q0, q1, q0}, limits, {0.5, 10.0});
  EXPECT_EQ(through.violation(limits), "");
  EXPECT_NEAR(through.times()[2] - through.times()[1], 10.0, 1e-12);
}

TEST_F(SimWorldMotion, TheArmTracksItsTrajectoriesAndSettles) {
  SimWorld world(TabletopScene{});
  Eigen::VectorXd goal(5);
  goal << 0.6, -0.7, -1.2, -0.9, 0.5;
  const MotionResult r = world.move_to(goal);
  EXPECT_EQ(r.status, MotionStatus::completed);
  EXPECT_LT((world.joints() - goal).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT(r.max_tracking_error_rad, 0.05) << "gravity and damping feed-forward keep the lag small";
  // Holding still: no drift under gravity.
  world.wait(1.0);
  EXPECT_LT((world.joints() - goal).cwiseAbs().maxCoeff(), 1e-3);
}

// The touching figure: perceive the tokens with the simulated camera, touch each at its perceived top centre;
// the fingertip must meet that very token within 5 mm of its true centre.
TEST_F(SimWorldMotion, TouchesEveryPerceivedTokenWithinFiveMillimetresOverTwentyLayouts) {
  vision::ImageSegmenter segmenter(tabletop_segmentation());
  double worst = 0.0;
  int touches = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SimWorld world(random_token_layout(seed, 5, randomize_view(TabletopScene{}, seed)));
    const vision::ImageSegmentation seen = segmenter.segment(world.render());
    ASSERT_EQ(seen.objects.size(), world.scene().tokens.size()) << "seed " << seed;
    for (const auto& object : seen.objects) {
      ASSERT_TRUE(object.robot);
      const auto intended = world.scene().nearest_object(object.robot->head<2>());
      ASSERT_TRUE(intended);
      const TouchResult r = world.touch(*object.robot);
      ASSERT_EQ(r.status, ActionStatus::done) << "seed " << seed << " " << intended->name << ": " << r.message;
      EXPECT_EQ(r.contact->geom, intended->name) << "seed " << seed;
      EXPECT_EQ(r.contact->arm_geom, "finger");
      const double miss = (r.contact->position.head<2>() - intended->centre.head<2>()).norm();
      EXPECT_LT(miss, 0.005) << "seed " << seed << " " << intended->name;
      worst = std::max(worst, miss);
      ++touches;
    }
  }
  std::cout << touches << " touches over 20 layouts, worst contact " << 1000.0 * worst
            << " mm from the token's centre\n";
}

TEST_F(SimWorldMotion, UnreachableAndEmptyTouchesAreStatusesAndTheArmStaysPut) {
  SimWorld world(TabletopScene{});
  const Eigen::VectorXd before = world.joints();
  const TouchResult far = world.touch(Eigen::Vector3d(1.5, 1.2, 0.4));
  EXPECT_EQ(far.status, ActionStatus::unreachable);
  EXPECT_NE(far.message.find("no posture"), std::string::npos) << far.message;
  EXPECT_LT((world.joints() - before).norm(), 1e-6);
  // Touching the air 20 cm above the table meets nothing.
  const TouchResult air = world.touch(Eigen::Vector3d(0.1, 0.0, world.scene().table_height + 0.2));
  EXPECT_EQ(air.status, ActionStatus::no_contact) << air.message;
  // Touching the bare table meets the table.
  const TouchResult table = world.touch(Eigen::Vector3d(0.0, 0.1, world.scene().table_height));
  ASSERT_EQ(table.status, ActionStatus::done) << table.message;
  EXPECT_EQ(table.contact->geom, "table_top");
  RIS_EXPECT_THROW_MSG(world.touch(Eigen::Vector3d(NAN, 0, 0)), InputError, "not finite");
}

TEST_F(SimWorldMotion, AContactTheArmRestsOnDoesNotBlockItsNextMotion) {
  SimWorld world(random_token_layout(2, 3));
  TouchParams stay;
  stay.retract = false;  // the finger stays on the token
  const Token& a = world.scene().tokens[0];
  const TouchResult first = world.touch(world.scene().token_top(a), stay);
  ASSERT_EQ(first.status, ActionStatus::done) << first.message;
  ASSERT_FALSE(world.arm_contacts().empty());
  const Token& b = world.scene().tokens[1];
  const TouchResult second = world.touch(world.scene().token_top(b));
  ASSERT_EQ(second.status, ActionStatus::done) << second.message;
  EXPECT_EQ(second.contact->geom, b.name);
}

TEST_F(SimWorldMotion, BadMotionParametersAreNamedAndUnreachableDrawingsDoNotStart) {
  ControlParams c;
  c.max_velocity_rad_s = 1e-9;
  RIS_EXPECT_THROW_MSG(c.validate(), InputError, "max_velocity_rad_s");
  SimWorld world(TabletopScene{});
  TouchParams t;
  t.step_m = 1e-9;
  RIS_EXPECT_THROW_MSG(world.touch(Eigen::Vector3d(0, 0, 0.4), t), InputError, "step");
  DrawParams d;
  d.speed_m_s = 0;
  RIS_EXPECT_THROW_MSG(world.draw({{{0.1, 0.1}}}, DrawingSheet{}, d), InputError, "speed");
  RIS_EXPECT_THROW_MSG(world.wait(NAN), InputError, "wait");
  RIS_EXPECT_THROW_MSG(world.draw({{{0.1, 0.1}}}, DrawingSheet{0, 0, INFINITY, 0.2}), InputError, "sheet");
  // A sheet beyond the arm's reach: nothing is drawn and the arm does not move.
  const Eigen::VectorXd before = world.joints();
  const DrawResult far = world.draw({{{0.0, 0.0}, {0.1, 0.0}}}, DrawingSheet{0.0, 1.6, 0.2, 0.2});
  EXPECT_EQ(far.status, ActionStatus::unreachable);
  EXPECT_TRUE(far.ink.empty());
  EXPECT_LT((world.joints() - before).norm(), 1e-6);
  // A trajectory that does not start where the arm is would make the servos jump.
  JointTrajectory jump;
  jump.append(0.0, Eigen::VectorXd::Constant(5, 0.5));
  jump.append(1.0, Eigen::VectorXd::Constant(5, 0.6));
  RIS_EXPECT_THROW_MSG(world.execute(jump), InputError, "starts", "rad away");
}

TEST_F(SimWorldMotion, ADrawingThatRunsIntoAnObjectIsBlocked) {
  TabletopScene scene;
  scene.boxes.push_back(Box{"obstacle", "red", 0.0, 0.05, 0, 0.03, 0.03, 0.03, false});
  SimWorld world(scene);
  const DrawResult r = world.draw({{{0.02, 0.1}, {0.18, 0.1}}}, DrawingSheet{0.0, 0.05, 0.2, 0.2});
  EXPECT_EQ(r.status, ActionStatus::blocked);
  EXPECT_NE(r.message.find("obstacle"), std::string::npos) << r.message;
}

TEST_F(SimWorldMotion, PointsAtPositionsInSpace) {
  SimWorld world(TabletopScene{});
  for (const Eigen::Vector3d& target : {Eigen::Vector3d(0.2, 0.15, 0.75), Eigen::Vector3d(-0.2, 0.1, 0.55),
                                       Eigen::Vector3d(0.0, -0.1, 0.9)}) {
    const PointResult r = world.point(target);
    ASSERT_EQ(r.status, ActionStatus::done) << target.transpose() << ": " << r.message;
    EXPECT_LT(r.miss_m, 0.005) << target.transpose();
    EXPECT_LT((r.pointed - target).norm(), 0.005) << target.transpose();
  }
  EXPECT_EQ(world.point(Eigen::Vector3d(3.0, 3.0, 3.0)).status, ActionStatus::unreachable);
}

TEST_F(SimWorldMotion, DrawsASquareThatTheCapturedInkShows) {
  SimWorld world(TabletopScene{});
  const DrawingSheet sheet{0.0, 0.05, 0.2, 0.2};
  const std::vector<std::vector<Eigen::Vector2d>> square = {
      {{0.05, 0.05}, {0.15, 0.05}, {0.15, 0.15}, {0.05, 0.15}, {0.05, 0.05}}};
  const DrawResult r = world.draw(square, sheet);
  ASSERT_EQ(r.status, ActionStatus::done) << r.message;
  ASSERT_FALSE(r.ink.empty());
  // Every ink point lies on the square's outline (within 2 mm).
  double worst = 0.0;
  for (const auto& line : r.ink)
    for (const auto& p : line) {
      const Eigen::Vector2d s = sheet.to_sheet(p.head<2>());
      const double d = std::min({std::abs(s.x() - 0.05), std::abs(s.x() - 0.15), std::abs(s.y() - 0.05), std::abs(s.y() - 0.15)});
      worst = std::max(worst, d);
    }
  EXPECT_LT(worst, 0.002);
  // The scan of the sheet: one closed square outline; filled, 10 × 10 cm = 100 × 100 px at 1 mm/px.
  const cv::Mat scan = capture_ink(r.ink, sheet, 200, 200, 0.002);
  cv::Mat gray;
  cv::cvtColor(scan, gray, cv::COLOR_BGR2GRAY);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(gray > 0, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  ASSERT_EQ(contours.size(), 1u);
  const cv::RotatedRect box = cv::minAreaRect(contours[0]);
  EXPECT_NEAR(box.size.width, 102.0, 4.0);
  EXPECT_NEAR(box.size.height, 102.0, 4.0);
  EXPECT_GT(cv::contourArea(contours[0]) / box.size.area(), 0.95);
  // The camera sees the ink on the table (the square's bottom edge runs through the image centre).
  world.move_to(world.home());
  const vision::Frame& frame = world.render();
  int darkest = 3 * 255;
  for (int row = 236; row <= 243; ++row) {
    const cv::Vec3b px = frame.bgr.at<cv::Vec3b>(row, 320);
    darkest = std::min(darkest, px[0] + px[1] + px[2]);
  }
  EXPECT_LT(darkest, 3 * 100) << "the ink is dark on the light table";
  EXPECT_GT(frame.bgr.at<cv::Vec3b>(200, 320)[0], 150) << "inside the square the table shows";
  RIS_EXPECT_THROW_MSG(world.draw({{{0.3, 0.1}}}, sheet), InputError, "off the");
}

TEST_F(SimWorldMotion, BoxesRestOnTheTableMarkersFloatAndFramesAreRecorded) {
  TabletopScene scene;
  scene.boxes.push_back(Box{"green_box", "green", 0.1, 0.0, 20.0, 0.03, 0.03, 0.03, true});
  scene.markers.push_back(Marker{"marker", "blue", 0.0, 0.0, 0.7, 0.02});
  SimWorld world(scene);
  world.wait(1.0);
  EXPECT_NEAR(world.body_position("green_box").z(), scene.table_height + 0.03, 1e-3);
  world.set_marker("marker", Eigen::Vector3d(-0.1, 0.05, 0.65));
  vision::ImageSegmenter segmenter(tabletop_segmentation());
  const vision::ImageSegmentation seen = segmenter.segment(world.render());
  ASSERT_EQ(seen.objects.size(), 2u);
  bool marker_seen = false;
  for (const auto& o : seen.objects) {
    // The marker's visible surface is its top: its centre is a radius lower.
    if (std::abs(o.robot->x() + 0.1) < 0.01) {
      marker_seen = true;
      EXPECT_NEAR(o.robot->z(), 0.65 + 0.02, 0.01);
    }
  }
  EXPECT_TRUE(marker_seen);
  RIS_EXPECT_THROW_MSG(world.set_marker("green_box", Eigen::Vector3d(0, 0, 1)), InputError, "not a marker");
  int frames = 0;
  const int id = world.record([&](const vision::Frame& f) { frames += !f.bgr.empty(); }, 10.0);
  int steps = 0;
  const int every = world.watch([&](SimWorld&) { ++steps; }, 100.0);
  world.wait(1.0);
  world.unwatch(id);
  world.wait(1.0);
  world.unwatch(every);
  EXPECT_NEAR(frames, 10, 1);
  EXPECT_NEAR(steps, 200, 2);
}

}  // namespace
}  // namespace ris::sim

namespace ris::sim {
namespace {

// Runs MuJoCo: no warning may be left behind (sim_fixture.h).
class SimWorldDepth : public test::MujocoTest {};

// The rendered depth as a point cloud through the vision component's 3D pipeline: the table plane removed,
// one cluster per box, each centroid on the box's visible surface.
TEST_F(SimWorldDepth, TheRenderedDepthGoesThroughThe3dPipeline) {
  TabletopScene scene;
  scene.boxes = {Box{"a", "green", -0.15, 0.10, 0, 0.03, 0.03, 0.03, false}, Box{"b", "red", 0.12, -0.08, 30, 0.04, 0.02, 0.025, false},
                 Box{"c", "black", 0.2, 0.15, 0, 0.02, 0.02, 0.05, false}};
  SimWorld world(scene);
  const vision::Frame& frame = world.render();
  const cloud::ColorCloud cloud = cloud::cloud_from_depth(frame.depth, *frame.intrinsics, frame.bgr);
  cloud::CloudSegmentationParams params;
  params.voxel_leaf_m = 0.005;
  params.plane_distance_m = 0.005;
  cloud::CloudSegmenter segmenter(params);
  const cloud::CloudSegmentation seg = segmenter.segment(cloud, frame.intrinsics);
  ASSERT_EQ(seg.objects.size(), 3u);
  for (const Box& b : scene.boxes) {
    double best = INFINITY;
    for (const auto& o : seg.objects) {
      const Eigen::Vector3d robot = *frame.robot_from_camera * o.centroid;
      best = std::min(best, (robot.head<2>() - Eigen::Vector2d(b.x, b.y)).norm());
    }
    EXPECT_LT(best, 0.01) << b.name;  // the sides seen in perspective pull the centroid a little
  }
}

}  // namespace
}  // namespace ris::sim

namespace ris::sim {
namespace {

TEST(SimParams, ControlTouchPointDrawAndSheetRoundTripThroughJson) {
  const auto c = test::expect_json_round_trip<ControlParams>(
      {{"max_velocity_rad_s", 2.0}, {"max_acceleration_rad_s2", 6.0}, {"settle_tolerance_rad", 2e-3},
       {"settle_timeout_s", 3.0}, {"ik", nlohmann::json::object({{"restarts", 7}})}});
  EXPECT_EQ(c.ik.restarts, 7);
  test::expect_json_round_trip<TouchParams>({{"approach_height_m", 0.08}, {"overshoot_m", 0.02},
                                             {"descent_speed_m_s", 0.05}, {"step_m", 0.004}, {"retract", false}});
  test::expect_json_round_trip<PointParams>(nlohmann::json::object({{"standoff_m", 0.2}}));
  const auto sheet = test::expect_json_round_trip<DrawingSheet>({{"centre_x", 0.05}, {"centre_y", -0.1},
                                                                 {"width_m", 0.3}, {"height_m", 0.25}});
  EXPECT_EQ(DrawingSheet::from_json(sheet.to_json()).to_world({0.1, 0.1}), sheet.to_world({0.1, 0.1}));
  test::expect_json_round_trip<DrawParams>({{"pen_up_m", 0.03}, {"press_m", 0.002}, {"speed_m_s", 0.05},
                                            {"step_m", 0.001}});

  // A wrong type and an unknown key name their path, also in the nested IK parameters; validate() runs.
  RIS_EXPECT_THROW_MSG(ControlParams::from_json({{"ik", {{"max_iterations", "many"}}}}), InputError,
                       "control.ik.max_iterations", "an integer in", "'many'");
  RIS_EXPECT_THROW_MSG(ControlParams::from_json({{"speed", 1.0}}), InputError, "control.speed", "unknown field 'speed'");
  RIS_EXPECT_THROW_MSG(ControlParams::from_json({{"max_velocity_rad_s", 50.0}}), InputError, "max_velocity_rad_s");
  RIS_EXPECT_THROW_MSG(TouchParams::from_json({{"retract", "no"}}), InputError, "touch.retract", "true or false", "'no'");
  RIS_EXPECT_THROW_MSG(PointParams::from_json({{"standoff", 0.1}}), InputError, "point.standoff", "unknown field");
  RIS_EXPECT_THROW_MSG(DrawingSheet::from_json({{"width_m", nullptr}}), InputError, "sheet.width_m", "a number", "null");
  RIS_EXPECT_THROW_MSG(DrawingSheet::from_json({{"width_m", -1}}), InputError, "drawing sheet");
  RIS_EXPECT_THROW_MSG(DrawParams::from_json({{"ink", "blue"}}), InputError, "draw.ink", "unknown field 'ink'");
}

}  // namespace
}  // namespace ris::sim
