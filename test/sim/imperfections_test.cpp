#include "ris/sim/imperfections.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include <opencv2/core.hpp>

#include "ris/core/error.h"
#include "ris/sim/hand_eye.h"
#include "ris/sim/sensor_model.h"
#include "ris/sim/world.h"
#include "sim/sim_fixture.h"
#include "support/test_util.h"

namespace ris::sim {
namespace {

// An ideal frame of 640 x 480: a plane at `far_m`, optionally a nearer square block (columns 260..379, rows
// 180..299) at `near_m`, grey everywhere (intensity `grey`) except a dark block (columns 40..119).
vision::Frame ideal_frame(double far_m, std::optional<double> near_m = std::nullopt, unsigned char grey = 128) {
  vision::Frame f;
  f.bgr.create(480, 640, CV_8UC3);
  f.bgr.setTo(cv::Scalar(grey, grey, grey));
  f.bgr(cv::Rect(40, 100, 80, 200)).setTo(cv::Scalar(5, 5, 5));
  f.depth.create(480, 640, CV_32FC1);
  f.depth.setTo(float(far_m));
  if (near_m) f.depth(cv::Rect(260, 180, 120, 120)).setTo(float(*near_m));
  return f;
}

const vision::PinholeIntrinsics kIntrinsics = vision::PinholeIntrinsics::from_fovy(640, 480, 45.0);

struct Stats {
  double mean = 0, sigma = 0;
  int valid = 0;
};
Stats stats(const cv::Mat& depth, const cv::Rect& r) {
  Stats s;
  double sum = 0, sum2 = 0;
  for (int v = r.y; v < r.y + r.height; ++v)
    for (int u = r.x; u < r.x + r.width; ++u)
      if (const float z = depth.at<float>(v, u); z > 0) sum += z, sum2 += double(z) * z, ++s.valid;
  s.mean = sum / s.valid;
  s.sigma = std::sqrt(std::max(0.0, sum2 / s.valid - s.mean * s.mean));
  return s;
}

TEST(SensorModel, AxialNoiseGrowsWithTheSquareOfTheDistanceAndDepthIsQuantizedInDisparity) {
  DepthNoiseParams d;
  ColorNoiseParams c;
  EXPECT_NEAR(d.axial_sigma(0.5), 0.0015, 2e-5);
  EXPECT_NEAR(d.axial_sigma(1.2), 0.0050, 2e-5);
  for (const double z : {0.5, 0.8, 1.2}) {
    SensorModel sensor(d, c, 7);
    vision::Frame out;
    sensor.apply(ideal_frame(z), kIntrinsics, kIntrinsics, out);
    const Stats s = stats(out.depth, cv::Rect(200, 100, 240, 280));
    // The quantization adds its own spread: a uniform error of one disparity step, Δz²/12.
    const double step = z * z * d.disparity_step_px / (d.disparity_focal_px * d.baseline_m);
    const double expected = std::sqrt(d.axial_sigma(z) * d.axial_sigma(z) + step * step / 12);
    std::cout << "z " << z << " m: sigma " << s.sigma * 1000 << " mm (model " << expected * 1000 << "), mean error "
              << (s.mean - z) * 1000 << " mm, step " << step * 1000 << " mm\n";
    EXPECT_NEAR(s.sigma, expected, 0.1 * expected);
    EXPECT_NEAR(s.mean, z, 0.1 * expected);
    // Every reading is a whole number of disparity steps.
    const double fb = d.disparity_focal_px * d.baseline_m;
    for (int u = 200; u < 210; ++u) {
      const double disparity = fb / out.depth.at<float>(240, u) / d.disparity_step_px;
      EXPECT_NEAR(disparity, std::round(disparity), 1e-3);
    }
  }
}

TEST(SensorModel, EdgesLoseReadingsOrFlyAndTheProjectorLeavesAShadow) {
  DepthNoiseParams d;
  SensorModel sensor(d, ColorNoiseParams{}, 3);
  vision::Frame out;
  sensor.apply(ideal_frame(0.8, 0.7), kIntrinsics, kIntrinsics, out);
  // The shadow: background left of the block (the projector is to the camera's +x) over f·b·(1/0.7 − 1/0.8) px.
  const double width = kIntrinsics.fx * d.baseline_m * (1 / 0.7 - 1 / 0.8);
  int shadowed = 0, flying = 0, edge_missing = 0, edges = 0;
  for (int v = 190; v < 290; ++v) {
    for (int u = 261 - int(width); u < 258; ++u) shadowed += out.depth.at<float>(v, u) == 0;
    // The block's right edge: columns 379 (block) and 380 (plane).
    for (const int u : {379, 380}) {
      const float z = out.depth.at<float>(v, u);
      ++edges;
      edge_missing += z == 0;
      flying += z > 0.72 && z < 0.78;
    }
  }
  std::cout << "shadow " << width << " px wide: " << shadowed << " of " << 100 * (int(width) - 3) << " missing; edges "
            << edge_missing << " missing, " << flying << " flying of " << edges << "\n";
  EXPECT_GT(width, 5.0);
  EXPECT_GE(shadowed, 95 * (int(width) - 3));
  EXPECT_NEAR(edge_missing, d.edge_dropout * edges, 0.1 * edges);
  EXPECT_GT(flying, 0.3 * d.flying_pixel * edges);
  // The block's far side (right) is not shadowed.
  EXPECT_LT(stats(out.depth, cv::Rect(382, 190, 20, 100)).valid, 2001);
  EXPECT_GT(stats(out.depth, cv::Rect(382, 190, 20, 100)).valid, 1900);
  // The dark patch: about dark_dropout of its pixels read nothing.
  const Stats dark = stats(out.depth, cv::Rect(45, 105, 70, 190));
  EXPECT_NEAR(1.0 - dark.valid / (70.0 * 190.0), d.dark_dropout, 0.03);
  // A shiny plane facing the camera 0.8 m away: its mirror spot, about the point below the middle of the
  // projector and the camera, floods the sensor; elsewhere the plane reads.
  vision::Frame shiny;
  sensor.apply(ideal_frame(0.8), kIntrinsics, kIntrinsics, shiny, Eigen::Vector4d(0, 0, -1, 0.8));
  const int spot_u = int(kIntrinsics.cx + kIntrinsics.fx * d.baseline_m / 2 / 0.8), spot_v = int(kIntrinsics.cy);
  const Stats spot = stats(shiny.depth, cv::Rect(spot_u - 10, spot_v - 10, 20, 20));
  EXPECT_LT(spot.valid, 400 * (1 - 0.8 * d.specular_dropout)) << "the mirror spot";
  EXPECT_EQ(stats(shiny.depth, cv::Rect(spot_u + 100, spot_v - 10, 20, 20)).valid, 400);
  // Out of range.
  vision::Frame near_out;
  sensor.apply(ideal_frame(0.3), kIntrinsics, kIntrinsics, near_out);
  EXPECT_EQ(cv::countNonZero(near_out.depth), 0);
}

TEST(SensorModel, ColourHasVignettingExposureDriftAndPhotonNoise) {
  ColorNoiseParams c;
  SensorModel sensor(DepthNoiseParams{}, c, 11);
  std::vector<double> centre_means;
  vision::Frame out;
  for (int k = 0; k < 40; ++k) {
    sensor.apply(ideal_frame(0.8, std::nullopt, 128), kIntrinsics, kIntrinsics, out);
    cv::Mat grey;
    cv::Mat centre = out.bgr(cv::Rect(300, 220, 40, 40));
    centre_means.push_back(cv::mean(centre)[1]);
    if (k == 0) {
      const double corner = cv::mean(out.bgr(cv::Rect(600, 440, 40, 40)))[1];
      std::cout << "centre " << centre_means[0] << " DN, corner " << corner << " DN\n";
      EXPECT_NEAR(corner / centre_means[0], 1.0 - 0.9 * c.vignetting, 0.05);
      // Noise within a flat patch: shot and read noise at the signal (blur spreads it: less than the model).
      cv::Scalar mean, sd;
      cv::meanStdDev(centre, mean, sd);
      const double model = std::sqrt(c.shot_noise_dn * mean[1] + c.read_noise_dn * c.read_noise_dn);
      EXPECT_GT(sd[1], 0.5 * model);
      EXPECT_LT(sd[1], 1.1 * model);
    }
  }
  double m = 0, s2 = 0;
  for (const double x : centre_means) m += x / 40;
  for (const double x : centre_means) s2 += (x - m) * (x - m) / 39;
  std::cout << "exposure: mean " << m << " DN, spread " << std::sqrt(s2) / m << "\n";
  EXPECT_GT(std::sqrt(s2) / m, 0.3 * c.exposure_sigma);
  EXPECT_LT(std::sqrt(s2) / m, 2.0 * c.exposure_sigma);
}

TEST(SensorModel, SeededRepeatableAndRestartable) {
  SensorModel a(DepthNoiseParams{}, ColorNoiseParams{}, 5), b(DepthNoiseParams{}, ColorNoiseParams{}, 5),
      other(DepthNoiseParams{}, ColorNoiseParams{}, 6);
  vision::Frame fa, fb, fo;
  const vision::Frame ideal = ideal_frame(0.8, 0.75);
  a.apply(ideal, kIntrinsics, kIntrinsics, fa);
  b.apply(ideal, kIntrinsics, kIntrinsics, fb);
  other.apply(ideal, kIntrinsics, kIntrinsics, fo);
  EXPECT_EQ(cv::norm(fa.depth, fb.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(fa.bgr, fb.bgr, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(fa.depth, fo.depth, cv::NORM_INF), 0.0);
  vision::Frame second;
  a.apply(ideal, kIntrinsics, kIntrinsics, second);
  EXPECT_GT(cv::norm(fa.depth, second.depth, cv::NORM_INF), 0.0);
  a.restart();
  a.apply(ideal, kIntrinsics, kIntrinsics, second);
  EXPECT_EQ(cv::norm(fa.bgr, second.bgr, cv::NORM_INF), 0.0);
}

TEST(SensorModel, TrueIntrinsicsResampleTheRendering) {
  // A rendering with one bright pixel at the principal point; a camera whose principal point is 5 px right and
  // 3 px down sees it there.
  ColorNoiseParams quiet;
  quiet.blur_sigma_px = quiet.vignetting = quiet.exposure_sigma = quiet.white_balance_sigma = 0;
  quiet.shot_noise_dn = quiet.read_noise_dn = 0;
  SensorModel sensor(DepthNoiseParams{}, quiet, 1);
  vision::Frame ideal = ideal_frame(0.8, std::nullopt, 0);
  const int cu = int(kIntrinsics.cx + 0.5), cv_ = int(kIntrinsics.cy + 0.5);
  ideal.bgr.at<cv::Vec3b>(cv_, cu) = {255, 255, 255};
  vision::PinholeIntrinsics truth = kIntrinsics;
  truth.cx = cu + 5 - (cu - kIntrinsics.cx);
  truth.cy = cv_ + 3 - (cv_ - kIntrinsics.cy);
  vision::Frame out;
  sensor.apply(ideal, kIntrinsics, truth, out);
  cv::Point at;
  cv::minMaxLoc(out.bgr.reshape(1, 480), nullptr, nullptr, nullptr, &at);
  EXPECT_EQ(at.y, cv_ + 3);
  EXPECT_EQ(at.x / 3, cu + 5);
}

TEST(Imperfections, ParametersAreValidatedByNameAndRoundTripThroughSceneJson) {
  TabletopScene s = random_token_layout(4, 3);
  s.world = WorldKind::realistic;
  s.imperfections.depth.edge_dropout = 0.2;
  s.imperfections.calibration.camera_rotation_deg = 0.5;
  const TabletopScene back = TabletopScene::from_json(s.to_json());
  EXPECT_EQ(back.world, WorldKind::realistic);
  EXPECT_EQ(back.imperfections.depth.edge_dropout, 0.2);
  EXPECT_EQ(back.imperfections.calibration.camera_rotation_deg, 0.5);
  EXPECT_EQ(back.imperfections.seed, s.imperfections.seed);
  nlohmann::json j = s.to_json();
  j["world"] = "perfect";
  RIS_EXPECT_THROW_MSG(TabletopScene::from_json(j), InputError, "scene.world", "ideal or realistic", "'perfect'");
  j = s.to_json();
  j["imperfections"]["depth"]["flying_pixel"] = 1.5;
  RIS_EXPECT_THROW_MSG(TabletopScene::from_json(j), InputError, "flying_pixel = 1.5");
  j = s.to_json();
  j["imperfections"]["colour"]["hue_noise"] = 1;
  RIS_EXPECT_THROW_MSG(TabletopScene::from_json(j), InputError, "hue_noise");
  RIS_EXPECT_THROW_MSG(parse_world_kind("real"), InputError, "ideal or realistic");
  // Seeded views give seeded worlds.
  EXPECT_NE(randomize_view(TabletopScene{}, 1).imperfections.seed, randomize_view(TabletopScene{}, 2).imperfections.seed);
}

TEST(Imperfections, CalibrationErrorsAreDrawnWithinTheirBoundsAndAreRealErrors) {
  Imperfections imp;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    imp.seed = seed;
    const CalibrationErrors e = draw_calibration_errors(imp, 640, 480, 5);
    const double t = e.camera_pose_error.translation().norm();
    const double r = Eigen::AngleAxisd(e.camera_pose_error.linear()).angle() * 180 / std::numbers::pi;
    EXPECT_GE(t, 0.005 - 1e-12);
    EXPECT_LE(t, 0.01 + 1e-12);
    EXPECT_GE(r, 0.5 - 1e-9);
    EXPECT_LE(r, 1.0 + 1e-9);
    EXPECT_LE(std::abs(e.fx_scale - 1), 0.02 + 1e-12);
    EXPECT_GE(std::abs(e.fx_scale - 1), 0.01 - 1e-12);
    EXPECT_LE(std::abs(e.cx_shift_px), 0.02 * 640 + 1e-9);
    EXPECT_EQ(e.encoder_offsets[0], 0.0);
    EXPECT_EQ(e.encoder_offsets[4], 0.0);
    EXPECT_LE(e.encoder_offsets.cwiseAbs().maxCoeff(), 0.3 * std::numbers::pi / 180 + 1e-12);
  }
  CameraCalibration c;
  c.intrinsics = kIntrinsics;
  c.encoder_offsets = Eigen::VectorXd::Constant(5, 0.001);
  c.robot_from_camera.translation() = Eigen::Vector3d(0.1, 0.2, 1.2);
  const CameraCalibration back = CameraCalibration::from_json(c.to_json());
  EXPECT_EQ(back.encoder_offsets, c.encoder_offsets);
  EXPECT_TRUE(back.robot_from_camera.isApprox(c.robot_from_camera));
  nlohmann::json j = c.to_json();
  j["encoder_offsets_rad"] = {0.0, 2.0};
  RIS_EXPECT_THROW_MSG(CameraCalibration::from_json(j), InputError, "encoder_offsets_rad", "2");
}

class RealisticWorld : public test::MujocoTest {};

TEST_F(RealisticWorld, TheRobotSeesWithTheNominalCameraUntilItCalibrates) {
  TabletopScene scene = random_token_layout(3, 4, randomize_view(TabletopScene{}, 3));
  scene.world = WorldKind::realistic;
  SimWorld w(scene);
  const auto [dt, dr] = pose_difference(w.nominal_calibration().robot_from_camera, w.true_calibration().robot_from_camera);
  EXPECT_GE(dt, 0.005);
  EXPECT_GE(dr, 0.5);
  const vision::Frame& f = w.render();
  EXPECT_TRUE(f.robot_from_camera->isApprox(w.nominal_calibration().robot_from_camera));
  // The encoders read the true angles plus their offsets.
  const Eigen::VectorXd offsets = w.true_calibration().encoder_offsets;
  EXPECT_GT(offsets.cwiseAbs().maxCoeff(), 0.0);
  Eigen::VectorXd truth(5);
  for (int i = 0; i < 5; ++i) truth[i] = w.data().get()->qpos[w.arm().qpos_addresses()[std::size_t(i)]];
  EXPECT_LT((w.joints() - truth - offsets).cwiseAbs().maxCoeff(), 1e-12);
  // Told the truth, the arm's angles read true.
  w.set_calibration(w.true_calibration());
  EXPECT_LT((w.joints() - truth).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(w.render().robot_from_camera->isApprox(w.true_calibration().robot_from_camera));
  CameraCalibration bad = w.true_calibration();
  bad.encoder_offsets = Eigen::VectorXd::Zero(3);
  RIS_EXPECT_THROW_MSG(w.set_calibration(bad), InputError, "3 encoder offsets", "5 joints");
}

// Every token of five layouts found in the realistic sensor's frames, and placed where it is once calibrated.
TEST_F(RealisticWorld, TheTabletopSegmentationFindsEveryTokenAndTheCalibrationPlacesIt) {
  vision::ImageSegmenter segmenter(tabletop_segmentation(WorldKind::realistic));
  std::vector<double> nominal_errors, calibrated_errors;
  int found = 0, tokens = 0;
  for (std::uint64_t seed = 31; seed <= 35; ++seed) {
    TabletopScene scene = random_token_layout(seed, 6, randomize_view(TabletopScene{}, seed));
    scene.world = WorldKind::realistic;
    SimWorld w(scene);
    const auto errors = [&](std::vector<double>& out, bool count) {
      const vision::ImageSegmentation seen = segmenter.segment(w.render());
      for (const Token& t : scene.tokens) {
        double best = INFINITY;
        for (const auto& o : seen.objects)
          if (o.robot) best = std::min(best, (o.robot->head<2>() - Eigen::Vector2d(t.x, t.y)).norm());
        if (count) ++tokens, found += best < 0.01;
        out.push_back(best);
      }
      if (count) {
        EXPECT_EQ(seen.objects.size(), scene.tokens.size()) << "seed " << seed;
      }
    };
    errors(nominal_errors, false);
    w.set_calibration(calibrate_hand_eye(scene).calibration);
    errors(calibrated_errors, true);
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  std::cout << found << "/" << tokens << " tokens found; median position error " << 1000 * median(nominal_errors)
            << " mm with the nominal camera, " << 1000 * median(calibrated_errors) << " mm calibrated\n";
  EXPECT_EQ(found, tokens);
  EXPECT_LT(median(calibrated_errors), 0.003);
  EXPECT_LT(median(calibrated_errors), median(nominal_errors));
}

// Free tokens: the suction cup lifts one the finger touches, puts it down, and a load heavier than the cup holds
// slips off.
TEST_F(RealisticWorld, TheSuctionCupLiftsAFreeTokenAndDropsALoadTooHeavy) {
  for (const double max_force : {6.0, 0.05}) {  // a 12 g token weighs 0.12 N
    TabletopScene scene;
    scene.world = WorldKind::realistic;
    scene.free_tokens = true;
    scene.gripper.max_force_n = max_force;
    Token t;
    t.name = "red_large_disc";
    t.x = 0.05;
    t.y = 0.0;
    scene.tokens = {t};
    SimWorld w(scene);
    w.set_calibration(w.true_calibration());  // this test is about the cup, not the camera
    const double rest = w.body_position(t.name).z();
    EXPECT_NEAR(rest, scene.table_height + Token::kThickness / 2, 5e-4);
    std::string why;
    EXPECT_FALSE(w.grip(t.name, &why));
    EXPECT_THAT(why, ::testing::HasSubstr("does not touch"));
    EXPECT_FALSE(w.grip("table_top", &why));
    EXPECT_THAT(why, ::testing::HasSubstr("not an object the suction cup can hold"));
    TouchParams down;
    down.retract = false;
    ASSERT_EQ(w.touch(scene.token_top(t), down).status, ActionStatus::done);
    ASSERT_TRUE(w.grip(t.name, &why)) << why;
    EXPECT_EQ(w.holding(), t.name);
    const auto up = w.inverse_kinematics({w.tip() + Eigen::Vector3d(0, 0, 0.06), Eigen::Vector3d(0, 0, -1)});
    ASSERT_TRUE(up);
    w.move_to(*up);
    w.wait(0.3);
    if (max_force > 1.0) {
      EXPECT_NEAR(w.body_position(t.name).z(), rest + 0.06, 0.01);
      EXPECT_EQ(w.holding(), t.name);
      w.release();
      w.wait(0.6);
      EXPECT_NEAR(w.body_position(t.name).z(), rest, 0.002) << "put down, it falls back onto the table";
      EXPECT_EQ(w.holding(), "");
    } else {
      EXPECT_EQ(w.holding(), "");
      EXPECT_EQ(w.dropped(), t.name);
      EXPECT_LT(w.body_position(t.name).z(), rest + 0.01);
    }
  }
}

TEST_F(RealisticWorld, HandEyeCalibrationFindsTheCameraWithinThreeMillimetresAndAThirdOfADegree) {
  TabletopScene scene = random_token_layout(5, 4, randomize_view(TabletopScene{}, 5));
  scene.world = WorldKind::realistic;
  const HandEyeResult r = calibrate_hand_eye(scene);
  std::cout << r.to_json().dump() << "\n";
  EXPECT_GE(r.views.size(), 12u);
  EXPECT_LT(r.translation_error_m, 0.003);
  EXPECT_LT(r.rotation_error_deg, 0.3);
  EXPECT_GT(r.nominal_translation_error_m, r.translation_error_m);
  EXPECT_LT(r.rms_px, 0.5);
  EXPECT_GT(r.nominal_rms_px, 3 * r.rms_px);
  // Too few views to fit.
  std::vector<MarkerView> few(r.views.begin(), r.views.begin() + 5);
  SimWorld w(scene);
  RIS_EXPECT_THROW_MSG(fit_hand_eye(few, w.nominal_calibration(), w.model()), InputError, "5 views", "at least 8");
}

// The same camera raised on its mount: the calibration found at one height holds at another once carried
// (the correction is in the camera's frame), as the Token Test's training views use it.
TEST_F(RealisticWorld, ACalibrationCarriedToTheSameCameraAtAnotherHeightHolds) {
  TabletopScene low = random_token_layout(6, 4, TabletopScene{});
  low.world = WorldKind::realistic;
  low.imperfections.seed = 61;
  TabletopScene high = low;
  high.camera_height = low.camera_height + 0.25;
  SimWorld calibrated(low), raised(high);
  const double found = calibrate_before_looking(calibrated);
  EXPECT_LT(found, 0.003);
  const Eigen::Vector3d truth = raised.true_calibration().robot_from_camera.translation();
  const double nominal_error = (raised.nominal_calibration().robot_from_camera.translation() - truth).norm();
  const double carried = carry_calibration_to(raised, calibrated);
  EXPECT_NEAR(carried, (raised.calibration().robot_from_camera.translation() - truth).norm(), 1e-12);
  EXPECT_LT(carried, 0.003) << "nominal: " << 1000 * nominal_error << " mm";
  EXPECT_GT(nominal_error, 2 * carried);
  const Eigen::AngleAxisd rotation(raised.calibration().robot_from_camera.linear().transpose() *
                                   raised.true_calibration().robot_from_camera.linear());
  EXPECT_LT(rotation.angle() * 180.0 / M_PI, 0.3);
  EXPECT_EQ(raised.calibration().intrinsics.fx, calibrated.calibration().intrinsics.fx) << "the same lens";
  // Another camera (other errors) or another lens is refused; the ideal world needs nothing.
  TabletopScene other = high;
  other.imperfections.seed = 62;
  SimWorld stranger(other);
  RIS_EXPECT_THROW_MSG(carry_calibration_to(stranger, calibrated), InputError, "cameras differ");
  CameraCalibration wide = raised.nominal_calibration();
  wide.intrinsics.fx *= 1.1;
  RIS_EXPECT_THROW_MSG(carry_calibration(calibrated.calibration(), calibrated.nominal_calibration(), wide), InputError,
                       "not the same camera");
  TabletopScene ideal = high;
  ideal.world = WorldKind::ideal;
  SimWorld exact(ideal);
  EXPECT_EQ(carry_calibration_to(exact, calibrated), 0.0);
}

// Free tokens stay where they lie while the arm touches one after another. They jumped off before: the arm's
// first link pressed 4.5 cm into the pedestal at every step (MuJoCo does not filter a body's contacts with a
// parent fixed to the world), and the solver, busy with that contact, let light bodies on the table gain energy.
TEST_F(RealisticWorld, FreeTokensStayPutWhileTheArmTouchesEveryOne) {
  for (const std::uint64_t seed : {3u, 4u}) {
    TabletopScene scene = random_token_layout(seed, 6, TabletopScene{});
    scene.free_tokens = true;
    SimWorld w(scene);
    double worst = 0.0;
    for (const Token& t : scene.tokens) {
      EXPECT_EQ(w.touch(scene.token_top(t)).status, ActionStatus::done) << t.name;
      for (const Token& o : scene.tokens) {
        const Eigen::Vector3d p = w.body_position(o.name);
        worst = std::max(worst, std::hypot(p.x() - o.x, p.y() - o.y));
      }
    }
    EXPECT_LT(worst, 0.002) << "seed " << seed << ": a token moved " << 1000 * worst << " mm";
  }
}

// Acting on tokens (the Token Test's part 6): the cup carries one onto another and beside it, touches one with
// another and brings it back, and the contact log says what the finger and the held token met, in order.
TEST_F(RealisticWorld, TheArmCarriesATokenOntoAnotherAndTouchesOneWithAnother) {
  TabletopScene scene;
  scene.world = WorldKind::realistic;
  scene.free_tokens = true;
  Token red, green, white;
  red.name = "red_large_disc", red.x = -0.08, red.y = 0.02;
  green.name = "green_large_square", green.shape = TokenShape::square, green.x = 0.06, green.y = 0.05;
  white.name = "white_small_disc", white.size = TokenSize::small, white.x = 0.0, white.y = -0.08;
  scene.tokens = {red, green, white};
  SimWorld w(scene);
  w.set_calibration(w.true_calibration());  // this test is about the arm, not the camera
  const Eigen::Vector3d green_top = scene.token_top(green);
  // On: the red disc comes to rest on the green square's top face.
  CarryResult c = w.carry(scene.token_top(red), green_top + Eigen::Vector3d(0, 0, Token::kThickness));
  ASSERT_EQ(c.status, ActionStatus::done) << c.message;
  EXPECT_EQ(c.object, red.name);
  EXPECT_EQ(w.holding(), "");
  w.wait(0.5);
  Eigen::Vector3d at = w.body_position(red.name);
  EXPECT_LT((at - w.body_position(green.name)).head<2>().norm(), 0.005);
  EXPECT_NEAR(at.z(), scene.table_height + 1.5 * Token::kThickness, 0.001);
  EXPECT_GT(c.mean_speed_m_s, 0.01);
  // Carried slowly: the same way at under half the speed.
  CarryParams slow;
  slow.speed_scale = 0.4;
  const Eigen::Vector3d beside(0.10, -0.10, scene.table_height + Token::kThickness);
  const CarryResult s = w.carry(w.body_position(red.name) + Eigen::Vector3d(0, 0, Token::kThickness / 2), beside, slow);
  ASSERT_EQ(s.status, ActionStatus::done) << s.message;
  w.wait(0.5);
  EXPECT_LT((w.body_position(red.name) - beside).head<2>().norm(), 0.005);
  EXPECT_LT(s.mean_speed_m_s, 0.6 * c.mean_speed_m_s);
  // Touch the white disc with the green square, which goes back where it was.
  const Eigen::Vector3d green_was = w.body_position(green.name);
  w.clear_contact_log();
  const TouchResult t = w.touch_with(green_top, scene.token_top(white));
  ASSERT_EQ(t.status, ActionStatus::done) << t.message;
  ASSERT_TRUE(t.contact);
  EXPECT_EQ(t.contact->arm_geom, green.name);
  EXPECT_EQ(t.contact->geom, white.name);
  w.wait(0.5);
  EXPECT_LT((w.body_position(green.name) - green_was).head<2>().norm(), 0.005);
  // The log: the finger met the green square first, then the green square met the white disc.
  std::vector<std::pair<std::string, std::string>> met;
  for (const auto& k : w.contact_log())
    if (k.geom != "table_top") met.emplace_back(k.arm_geom, k.geom);
  ASSERT_GE(met.size(), 2u);
  EXPECT_EQ(met[0], (std::pair<std::string, std::string>{"finger", green.name}));
  EXPECT_NE(std::find(met.begin(), met.end(), std::pair<std::string, std::string>{green.name, white.name}), met.end());
  // Nothing to pick up where nothing lies, and a goal out of reach: nothing moves.
  EXPECT_EQ(w.carry(Eigen::Vector3d(0.12, 0.12, scene.table_height), beside).status, ActionStatus::no_contact);
  const Eigen::Vector3d white_was = w.body_position(white.name);
  EXPECT_EQ(w.carry(scene.token_top(white), Eigen::Vector3d(3.0, 0.0, scene.table_height)).status, ActionStatus::unreachable);
  EXPECT_LT((w.body_position(white.name) - white_was).norm(), 0.002);
  CarryParams bad;
  bad.speed_scale = 0.0;
  EXPECT_THROW(w.carry(scene.token_top(white), beside, bad), InputError);
}

// A camera on the person's side, turned back toward the arm (the one that watches actions): the robot's frame
// of what it sees is right, and hand-eye calibration finds it as it finds the overhead one.
TEST_F(RealisticWorld, ATiltedCameraSeesInTheRobotsFrameAndCalibrates) {
  TabletopScene scene;
  scene.camera_y = 0.45;
  scene.camera_tilt_deg = 29.0;
  Box box;
  box.name = "green_box";
  box.x = 0.05;
  box.y = -0.02;
  scene.boxes = {box};
  {
    SimWorld ideal(scene);
    vision::ImageSegmenter segmenter(tabletop_segmentation(WorldKind::ideal));
    const vision::ImageSegmentation seg = segmenter.segment(ideal.render());
    // The box, and the arm's pedestal at the far edge of the view.
    ASSERT_GE(seg.objects.size(), 1u);
    const Eigen::Vector3d top(box.x, box.y, scene.table_height + 2 * box.half_z);
    std::optional<Eigen::Vector3d> seen;
    for (const auto& o : seg.objects)
      if (o.robot && (!seen || (o.robot->head<2>() - top.head<2>()).norm() < (seen->head<2>() - top.head<2>()).norm()))
        seen = *o.robot;
    ASSERT_TRUE(seen);
    // The camera sees the top and the face toward it: their centroid lies over the box, within its half size.
    EXPECT_LT((seen->head<2>() - top.head<2>()).norm(), box.half_y) << seen->transpose();
    EXPECT_NEAR(seen->z(), top.z(), box.half_z);
  }
  scene.world = WorldKind::realistic;
  scene.imperfections.seed = 12;
  const HandEyeResult r = calibrate_hand_eye(scene);
  EXPECT_GE(r.views.size(), 12u);
  EXPECT_LT(r.translation_error_m, 0.003);
  EXPECT_LT(r.rotation_error_deg, 0.3);
  scene.camera_tilt_deg = 61.0;
  RIS_EXPECT_THROW_MSG(scene.validate(), InputError, "camera_tilt_deg = 61");
}

}  // namespace
}  // namespace ris::sim
