#include "ris/execution/execution.h"

#include <gtest/gtest.h>

#include <atomic>
#include <fmt/format.h>
#include <iostream>
#include <thread>

#include "ris/core/error.h"
#include "ris/execution/action_library.h"
#include "ris/execution/demonstrations.h"
#include "ris/sim/hand_eye.h"
#include "ris/vision/box_sight.h"
#include "ris/vision/image_segmentation.h"
#include "sim/sim_fixture.h"
#include "support/test_util.h"

namespace ris::execution {
namespace {

// Runs MuJoCo: no warning may be left behind (sim_fixture.h).
class Execution : public test::MujocoTest {};

TEST_F(Execution, DemonstrationsOfEightActionsInNearTwinsAreRecognizedLeaveOneOut) {
  DemoParams p;
  p.color_feature = true;
  std::vector<std::vector<FeatureTrajectory>> demos;
  for (const auto& a : demonstrable_actions()) demos.push_back(demonstrate(a, 10, p));
  int right = 0, total = 0;
  for (std::size_t a = 0; a < demos.size(); ++a)
    for (std::size_t held_out = 0; held_out < demos[a].size(); ++held_out) {
      ActionLibrary lib({"x", "y", "z", "red"});
      for (std::size_t b = 0; b < demos.size(); ++b) {
        std::vector<FeatureTrajectory> reps = demos[b];
        if (b == a) reps.erase(reps.begin() + std::ptrdiff_t(held_out));
        lib.teach(demonstrable_actions()[b], reps);
      }
      right += lib.recognize(demos[a][held_out])[0].name == demonstrable_actions()[a];
      ++total;
    }
  std::cout << "leave-one-out: " << right << "/" << total << "\n";
  EXPECT_GE(right, 0.95 * total);
  RIS_EXPECT_THROW_MSG(demonstrate("juggle", 1, p), InputError, "juggle", "wax");
}

TEST_F(Execution, TheSuctionCupHoldsAFreeBoxThatCollidesAndCanSlip) {
  const sim::Box box = demonstration_box();
  RolloutParams p;
  ASSERT_EQ(p.handling, Handling::suction) << "held by the cup, not welded, by default";
  const sim::TabletopScene scene = execution_scene(box, p.timestep_s, false, p.handling);
  EXPECT_FALSE(scene.held);
  ASSERT_EQ(scene.boxes.size(), 1u);
  EXPECT_TRUE(scene.contacts) << "a free box rests on the table by contact";
  sim::SimWorld world(scene);
  // Above the table, the cup takes the box on the fingertip; the box follows the finger.
  const auto above = world.inverse_kinematics({Eigen::Vector3d(0.0, 0.0, scene.table_height + 0.15), Eigen::Vector3d(0, 0, -1)});
  ASSERT_TRUE(above);
  world.reset(*above);
  std::string why;
  ASSERT_TRUE(world.hold_at_fingertip(box.name, box.half_z, &why)) << why;
  EXPECT_EQ(world.holding(), box.name);
  world.wait(0.5);
  EXPECT_LT((world.body_position(box.name) - (world.fingertip() + world.finger_axis() * box.half_z)).norm(), 0.003);
  // Let go: it falls onto the table and stays there (it jumped off before the arm's first link stopped pressing
  // into the pedestal).
  world.release();
  world.wait(1.0);
  EXPECT_NEAR(world.body_position(box.name).z(), scene.table_height + box.half_z, 0.002);
  // A box too heavy for the cup slips off.
  sim::TabletopScene weak = scene;
  weak.gripper.max_force_n = 0.05;
  sim::SimWorld slipping(weak);
  slipping.reset(*above);
  ASSERT_TRUE(slipping.hold_at_fingertip(box.name, box.half_z, &why)) << why;
  slipping.wait(0.5);
  EXPECT_EQ(slipping.holding(), "");
  EXPECT_EQ(slipping.dropped(), box.name);
  RIS_EXPECT_THROW_MSG(world.place("table", Eigen::Vector3d::Zero(), Eigen::Vector4d(1, 0, 0, 0)), InputError,
                       "'table' is not a free body");
}

// A rollout says whether the cup held the box: a start posture that leaves the box no room above the table is
// reported (the box slips off), not only measured as a poor genome.
TEST_F(Execution, ARolloutReportsWhenTheCupLosesTheBox) {
  const sim::Box box = demonstration_box();
  RolloutParams p;
  p.steps = 2;
  const sim::TabletopScene scene = execution_scene(box, p.timestep_s, true, p.handling);
  sim::SimWorld world(scene);
  const auto posture = [&](double height_m) {
    const auto q = world.inverse_kinematics({Eigen::Vector3d(0.0, 0.0, scene.table_height + height_m), Eigen::Vector3d(0, 0, -1)});
    EXPECT_TRUE(q) << "no posture with the fingertip " << height_m << " m above the table";
    return q.value_or(world.home());
  };
  const auto run = [&](const Eigen::VectorXd& q) {
    const Rollout rollout(box, p, 1.0, q);
    pagmo::vector_double genome;
    for (int s = 0; s < p.steps; ++s)
      for (int j = 0; j < 3; ++j) genome.push_back(q[j]);
    std::string grip = "unset";
    rollout.run(genome, {}, 20.0, &grip);
    return grip;
  };
  EXPECT_EQ(run(posture(0.15)), "") << "held from start to end";
  // A 6 cm box on a fingertip 2 cm above the table: the table pushes it off the cup harder than the cup holds.
  EXPECT_NE(run(posture(0.02)).find("slipped off the cup"), std::string::npos);
}

TEST_F(Execution, APushMovesAFreeBoxOnlyByContact) {
  const auto demos = demonstrate("push", 5, DemoParams{});
  const Generalization g = generalize(demos);
  ExecuteParams params = ExecuteParams::ik_seeded(evolution::Optimizer::cmaes);
  params.rollout.handling = Handling::pushed;
  params.max_evaluations = 60;
  params.population = 10;
  params.threads = 1;
  const ExecuteResult r = execute_action(g, demonstration_box(), params);
  std::cout << "push: IK start RMS " << 1000 * r.ik_seed_rms_m.transpose() << " mm, after " << r.evaluations
            << " rollouts " << 1000 * r.rms_m.transpose() << " mm\n";
  // The box rested where the push starts, and the finger moved it along x.
  EXPECT_NEAR(r.object.x, g(0.0).x(), 1e-9);
  const double moved = r.executed.values(r.executed.samples() - 1, 0) - r.executed.values(0, 0);
  EXPECT_GT(moved, 0.05) << "the demonstrations push 12 cm along +x";
  EXPECT_LT(r.rms_m.x(), 0.03);
  EXPECT_LT(r.ik_seed_rms_m.x(), 0.03) << "the finger starts behind the box, on the face away from the push";
  // A "push" that does not move the box has no direction.
  const Generalization still = generalize(demonstrate("lift", 3, DemoParams{}));
  RIS_EXPECT_THROW_MSG(execute_action(still, demonstration_box(), params), InputError, "no direction to push in");
}

// The camera does not measure a box at its centre, nor at its top face: the IK start models where it does
// (vision/box_sight.h) with the camera the robot believes in. Checked against the segmenter on rendered frames.
// (Its own fixture: no threaded code of ris runs here, and ThreadSanitizer, which runs Execution.*, flags the
// uninstrumented OpenCV's own TBB workers in the 640 px segmentation.)
class BoxSightWorld : public test::MujocoTest {};
TEST_F(BoxSightWorld, TheCameraMeasuresABoxWhereTheModelSays) {
  for (const auto kind : {sim::WorldKind::ideal, sim::WorldKind::realistic}) {
    sim::TabletopScene scene;
    watch_actions_from_persons_side(scene);
    sim::Box box = demonstration_box();
    scene.boxes.push_back(box);
    scene.world = kind;
    scene.imperfections.seed = 4;
    sim::SimWorld world(scene);
    if (kind == sim::WorldKind::realistic) sim::calibrate_world(world, {});
    vision::ImageSegmenter segmenter(sim::tabletop_segmentation(kind));
    vision::CameraModel camera;
    camera.intrinsics = world.calibration().intrinsics;
    camera.robot_from_camera = world.calibration().robot_from_camera;
    camera.image = {scene.image_width, scene.image_height};
    const double rest_z = scene.table_height + box.half_z;
    for (const Eigen::Vector3d& centre : {Eigen::Vector3d(-0.06, 0.0, rest_z), Eigen::Vector3d(0.05, 0.04, rest_z),
                                         Eigen::Vector3d(0.0, -0.04, rest_z + 0.1)}) {
      world.set_marker(box.name, centre);
      const vision::ImageSegmentation seg = segmenter.segment(world.render());
      const vision::ImageObject* seen = nullptr;  // the object nearest the box (the arm's pedestal is in view too)
      for (const auto& o : seg.objects)
        if (o.robot && (!seen || (*o.robot - centre).norm() < (*seen->robot - centre).norm())) seen = &o;
      ASSERT_TRUE(seen);
      const Eigen::Vector3d measured = *seen->robot;
      vision::BoxShape shape;
      shape.robot_from_box.translation() = centre;
      shape.half_extents << box.half_x, box.half_y, box.half_z;
      const auto modelled = vision::seen_point(shape, camera);
      ASSERT_TRUE(modelled);
      const Eigen::Vector3d m = 1000 * (measured - centre), e = 1000 * (*modelled - centre);
      const std::string where = fmt::format(
          "{} world, box at ({}, {}, {}): measured ({:.1f}, {:.1f}, {:.1f}) mm from the centre, modelled ({:.1f}, {:.1f}, "
          "{:.1f})",
          sim::kWorldKinds.name(kind), centre.x(), centre.y(), centre.z(), m.x(), m.y(), m.z(), e.x(), e.y(), e.z());
      EXPECT_LT((measured - *modelled).cwiseAbs().maxCoeff(), kind == sim::WorldKind::ideal ? 0.0015 : 0.003) << where;
      // The top face's centre, what the robot took the measurement for before, is a centimetre off.
      EXPECT_GT((measured - (centre + Eigen::Vector3d(0, 0, box.half_z))).norm(), 0.01) << where;
      // And the centre the model gives for the measurement is the box's.
      const auto centre_back = vision::centre_seen_at(measured, shape, camera, rest_z);
      ASSERT_TRUE(centre_back);
      if (centre.z() == rest_z) {
        EXPECT_LT((*centre_back - centre).norm(), 0.003) << where;
      }
    }
  }
}

TEST_F(Execution, TheRealisticRobotCalibratesBeforeItsRollouts) {
  const Generalization g = generalize(demonstrate("lift", 3, DemoParams{}));
  ExecuteParams params = ExecuteParams::ik_seeded(evolution::Optimizer::cmaes);
  params.rollout.world = sim::WorldKind::realistic;
  params.rollout.world_seed = 7;
  params.max_evaluations = 41;
  params.threads = 1;
  const ExecuteResult r = execute_action(g, demonstration_box(), params);
  ASSERT_TRUE(r.calibration);
  EXPECT_LT(r.calibration_error_m, 0.003);
  EXPECT_LT(r.rms_m.maxCoeff(), 0.02) << 1000 * r.rms_m.transpose() << " mm";
  // A camera read out at a quarter of its size is the camera of that size: the nominal 640 x 480 one at 0.25 is
  // the nominal 160 x 120 one.
  sim::CameraCalibration full;
  full.intrinsics = vision::PinholeIntrinsics::from_fovy(640, 480, 45.0);
  const vision::PinholeIntrinsics small = vision::PinholeIntrinsics::from_fovy(160, 120, 45.0);
  const sim::CameraCalibration quarter = full.at_scale(0.25);
  EXPECT_NEAR(quarter.intrinsics.fx, small.fx, 1e-9);
  EXPECT_NEAR(quarter.intrinsics.fy, small.fy, 1e-9);
  EXPECT_NEAR(quarter.intrinsics.cx, small.cx, 1e-9);
  EXPECT_NEAR(quarter.intrinsics.cy, small.cy, 1e-9);
  EXPECT_TRUE(r.calibration->at_scale(0.25).robot_from_camera.isApprox(r.calibration->robot_from_camera));
  RIS_EXPECT_THROW_MSG(r.calibration->at_scale(0.0), InputError, "scale 0");
}

TEST_F(Execution, ARolloutMovesTheHeldBoxAndTheIkSeedIsAlreadyClose) {
  const auto demos = demonstrate("wax", 5, DemoParams{});
  const Generalization g = generalize(demos);
  ExecuteParams params;
  params.max_evaluations = 60;
  params.population = 10;  // 2 × 10 + 1 <= 60
  params.threads = 1;
  const ExecuteResult r = execute_action(g, demonstration_box(), params);
  std::cout << "IK seed d " << r.ik_seed_discrepancy << ", after " << r.evaluations << " rollouts d " << r.discrepancy
            << ", RMS " << r.rms_m.transpose() * 1000 << " mm\n";
  EXPECT_LT(r.rms_m.maxCoeff(), 0.02);
  // Seeded: the same run again gives the same winner.
  const ExecuteResult again = execute_action(g, demonstration_box(), params);
  EXPECT_EQ(again.genome, r.genome);
  EXPECT_EQ(again.discrepancy, r.discrepancy);
  params.population = 4;
  RIS_EXPECT_THROW_MSG(execute_action(g, demonstration_box(), params), InputError, "population = 4");
  ASSERT_EQ(r.waypoints.size(), 10u);
  EXPECT_EQ(r.genome.size(), 30u);
}

// `ris experiment waxing --sensor camera` and `ris action execute --threads 2` with the camera crashed at exit
// (heap corruption, then a segfault): each TBB worker kept its world and camera in thread-local storage, destroyed
// by the worker during process exit, after the EGL driver. The child process runs the GA's parallel camera
// rollouts and exits; under AddressSanitizer (scripts/run test-asan) a use after free or a double free in that
// teardown fails it.
TEST_F(Execution, CameraRolloutsOnTwoThreadsEndCleanlyAtExit) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const Generalization g = generalize(demonstrate("wax", 3, DemoParams{}));
  EXPECT_EXIT(
      {
        ExecuteParams params = ExecuteParams::ik_seeded(evolution::Optimizer::thesis_ga);
        params.rollout.sensor = Sensor::camera;
        params.rollout.camera_width = 64;
        params.rollout.samples = 12;
        params.population = 6;
        params.max_evaluations = 13;
        params.threads = 2;
        const ExecuteResult r = execute_action(g, demonstration_box(), params);
        std::exit(r.evaluations >= 13 && r.executed.samples() > 0 ? 0 : 3);
      },
      testing::ExitedWithCode(0), "");
}

TEST_F(Execution, RolloutsShareAPoolOfWorldsAcrossThreads) {
  const Generalization g = generalize(demonstrate("wax", 3, DemoParams{}));
  RolloutParams rp;
  rp.sensor = Sensor::camera;
  rp.camera_width = 64;
  rp.samples = 8;
  auto rollout = std::make_shared<Rollout>(demonstration_box(), rp, 1.0, Eigen::VectorXd::Zero(5));
  const pagmo::vector_double genome(rollout->dimension(), 0.1);
  const FeatureTrajectory here = rollout->run(genome);
  // One after another on other threads: the same world serves each (its camera moves between threads).
  FeatureTrajectory there;
  for (int k = 0; k < 2; ++k) std::thread([&] { there = rollout->run(genome); }).join();
  EXPECT_EQ(rollout->worlds(), 1u);
  EXPECT_EQ(there.values, here.values);  // the sensor's noise restarts with each rollout
  // At once on two threads: two worlds.
  std::vector<std::thread> both;
  std::atomic<int> done{0};
  for (int k = 0; k < 2; ++k) both.emplace_back([&] {
    for (int i = 0; i < 3; ++i) done += rollout->run(genome).values == here.values;
  });
  for (auto& t : both) t.join();
  EXPECT_EQ(done.load(), 6);
  EXPECT_LE(rollout->worlds(), 2u);
  EXPECT_EQ(rollout->count(), 9u);
}

TEST(RolloutParams, JsonRoundTripsAndNamesBadFields) {
  const auto q = test::expect_json_round_trip<RolloutParams>(
      {{"joints", {"j1", "j2"}}, {"steps", 8}, {"samples", 30}, {"sensor", "camera"}, {"timestep_s", 0.004},
       {"camera_width", 320}, {"contacts", true}});
  EXPECT_EQ(q.sensor, Sensor::camera);
  RIS_EXPECT_THROW_MSG(RolloutParams::from_json({{"joints", "j1"}}), InputError,
                       "rollout.joints: expected an array, got 'j1'");
  RIS_EXPECT_THROW_MSG(RolloutParams::from_json({{"sensor", "lidar"}}), InputError,
                       "rollout.sensor: expected ground-truth or camera, got 'lidar'");
  RIS_EXPECT_THROW_MSG(parse_sensor("lidar"), InputError, "sensor: expected ground-truth or camera, got 'lidar'");
}

TEST(ExecuteParams, JsonRoundTripsAndNamesBadFields) {
  const auto q = test::expect_json_round_trip<ExecuteParams>(
      {{"rollout", {{"sensor", "camera"}, {"steps", 6}}}, {"optimizer", "ga"}, {"ga", {{"crossover", "uniform"}}},
       {"population", 12}, {"max_evaluations", 500}, {"cmaes_sigma0", 0.05}, {"search_radius_rad", 0.2},
       {"seed_with_ik", false}, {"ik_start", "path"}, {"threads", 2}, {"seed", 9},
       {"dtw", {{"mode", "joint"}, {"window", 0.5}}}});
  EXPECT_EQ(q.rollout.sensor, Sensor::camera);
  EXPECT_EQ(q.ik_start, IkStart::path);
  EXPECT_EQ(q.optimizer, evolution::Optimizer::thesis_ga);
  EXPECT_EQ(q.ga.crossover, evolution::Crossover::uniform);
  EXPECT_EQ(q.dtw.mode, DtwMode::joint);
  RIS_EXPECT_THROW_MSG(ExecuteParams::from_json({{"rollout", {{"steps", "ten"}}}}), InputError,
                       "execute.rollout.steps: expected an integer in [", "got 'ten'");
  RIS_EXPECT_THROW_MSG(ExecuteParams::from_json({{"budget", 10}}), InputError, "execute.budget",
                       "unknown field 'budget'");
  RIS_EXPECT_THROW_MSG(ExecuteParams::from_json({{"population", 4}}), InputError, "population = 4");
  RIS_EXPECT_THROW_MSG(ExecuteParams::from_json({{"ik_start", "above"}}), InputError, "ik_start", "above");
}

TEST(ExecuteParams, TheNamedSearchesAreRisAndTheThesis) {
  const ExecuteParams ours = ExecuteParams::ik_seeded(evolution::Optimizer::cmaes);
  EXPECT_EQ(ours.optimizer, evolution::Optimizer::cmaes);
  EXPECT_TRUE(ours.seed_with_ik);
  EXPECT_EQ(ours.search_radius_rad, 0.5);
  EXPECT_EQ(ours.cmaes_sigma0, 0.01);
  const ExecuteParams ga = ExecuteParams::ik_seeded(evolution::Optimizer::thesis_ga);
  EXPECT_EQ(ga.optimizer, evolution::Optimizer::thesis_ga);
  EXPECT_TRUE(ga.seed_with_ik);
  EXPECT_EQ(ga.search_radius_rad, 0.5);
  EXPECT_EQ(ga.cmaes_sigma0, ExecuteParams{}.cmaes_sigma0);
  for (const auto o : {evolution::Optimizer::thesis_ga, evolution::Optimizer::cmaes}) {
    const ExecuteParams thesis = ExecuteParams::from_random(o);
    EXPECT_EQ(thesis.optimizer, o);
    EXPECT_FALSE(thesis.seed_with_ik);
    EXPECT_EQ(thesis.search_radius_rad, 0.0);
    EXPECT_EQ(thesis.cmaes_sigma0, ExecuteParams{}.cmaes_sigma0);
    EXPECT_EQ(thesis.population, ExecuteParams{}.population);
    EXPECT_EQ(thesis.max_evaluations, ExecuteParams{}.max_evaluations);
  }
}

}  // namespace
}  // namespace ris::execution
