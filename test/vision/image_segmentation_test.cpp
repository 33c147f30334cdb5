#include "ris/vision/image_segmentation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <random>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/imgcodecs.hpp>

#include "ris/core/error.h"
#include "ris/vision/image_features.h"
#include "support/synthetic_images.h"
#include "support/test_util.h"

namespace ris::vision {
namespace {

using test::draw_disc;

using test::draw_rect;

const cv::Scalar kWhite(235, 235, 235);

const cv::Scalar kBlue(200, 80, 30);  // BGR: B − G = 120, hue ≈ 215°

SegmentationParams params_for(SegmentationMethod m) { return ris::test::blue_object_params(m); }

const SegmentationMethod kMethods[] = {SegmentationMethod::rgb_subtraction, SegmentationMethod::hsv_hue,
                                       SegmentationMethod::canny};

double angle_diff_deg(double a, double b, double period) {
  const double d = std::fmod(std::abs(a - b), period);
  return std::min(d, period - d);
}

// ---- the three methods -------------------------------------------------------------------------------------------
cv::Mat three_color_scene() {
  cv::Mat img(300, 400, CV_8UC3, kWhite);
  draw_disc(img, 80, 80, 30, cv::Scalar(200, 80, 30));    // blue
  draw_disc(img, 200, 150, 35, cv::Scalar(40, 180, 40));  // green
  draw_rect(img, 320, 200, 80, 40, 20, cv::Scalar(30, 30, 210));  // red
  return img;
}

// ---- geometry on synthetic images with known truth -------------------------------------------------------------
TEST(ImageSegmentation, DiscsMatchTheirGeometryWithEveryMethod) {
  for (const SegmentationMethod m : kMethods) {
    for (const double r : {20.0, 33.3, 61.7}) {
      cv::Mat img(360, 480, CV_8UC3, kWhite);
      const double cx = 241.37, cy = 170.81;
      draw_disc(img, cx, cy, r, kBlue);
      ImageSegmenter seg(params_for(m));
      const ImageSegmentation out = seg.segment(img);
      ASSERT_EQ(out.objects.size(), 1u) << to_string(m) << " r=" << r;
      const Eigen::VectorXd& f = out.objects[0].features;
      SCOPED_TRACE(to_string(m) + " r=" + std::to_string(r));
      EXPECT_NEAR(f[kArea], std::numbers::pi * r * r, 0.02 * std::numbers::pi * r * r);
      EXPECT_NEAR(f[kRectangularity], std::numbers::pi / 4.0, 0.03);
      EXPECT_GT(f[kSolidity], 0.97);
      EXPECT_NEAR(f[kRadius], r, 0.02 * r);
      EXPECT_NEAR(f[kCentroidX], cx, 0.1);
      EXPECT_NEAR(f[kCentroidY], cy, 0.1);
      EXPECT_NEAR(f[kAspectRatio], 1.0, 0.05);
      EXPECT_NEAR(f[kArc], 2.0 * std::numbers::pi * r, 0.1 * 2.0 * std::numbers::pi * r);
      EXPECT_FALSE(out.objects[0].touches_border);
    }
  }
}

TEST(ImageSegmentation, RotatedRectanglesGiveAngleAndAxes) {
  for (const SegmentationMethod m : kMethods) {
    for (const double angle : {0.0, 7.5, 30.0, 45.0, 61.0, 90.0, 118.0, 151.0, 179.0}) {
      cv::Mat img(400, 400, CV_8UC3, kWhite);
      const double a = 160.0, b = 70.0;
      draw_rect(img, 200.4, 199.7, a, b, angle, kBlue);
      ImageSegmenter seg(params_for(m));
      const ImageSegmentation out = seg.segment(img);
      ASSERT_EQ(out.objects.size(), 1u);
      const Eigen::VectorXd& f = out.objects[0].features;
      SCOPED_TRACE(to_string(m) + " angle=" + std::to_string(angle));
      EXPECT_LE(angle_diff_deg(f[kRotation], angle, 180.0), 1.0) << f[kRotation];
      EXPECT_GE(f[kRotation], 0.0);
      EXPECT_LT(f[kRotation], 180.0);
      EXPECT_NEAR(f[kMaxAxis], a, 0.02 * a);
      EXPECT_NEAR(f[kMinAxis], b, 0.02 * b);
      EXPECT_NEAR(f[kArea], a * b, 0.02 * a * b);
      EXPECT_NEAR(f[kRectangularity], 1.0, 0.03);
      EXPECT_GT(f[kSolidity], 0.98);
      EXPECT_NEAR(f[kAspectRatio], b / a, 0.02);
    }
  }
}

// Seeded sweep: random radii, centres, sizes and angles; prints the worst error of each figure per method.
TEST(ImageSegmentation, SeededSweepOfDiscsAndRectanglesStaysWithinTheFigures) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const SegmentationMethod m : kMethods) {
    ImageSegmenter seg(params_for(m));
    double area = 0, rect = 0, solid = 1, radius = 0, angle = 0, axes = 0;
    cv::Mat img(400, 400, CV_8UC3);
    for (int trial = 0; trial < 40; ++trial) {
      img.setTo(kWhite);
      const double r = 20.0 + 60.0 * unit(rng), cx = 150 + 100 * unit(rng), cy = 150 + 100 * unit(rng);
      draw_disc(img, cx, cy, r, kBlue);
      const auto disc = seg.segment(img);
      ASSERT_EQ(disc.objects.size(), 1u) << "r=" << r;
      const Eigen::VectorXd& f = disc.objects[0].features;
      area = std::max(area, std::abs(f[kArea] / (std::numbers::pi * r * r) - 1.0));
      rect = std::max(rect, std::abs(f[kRectangularity] - std::numbers::pi / 4.0));
      solid = std::min(solid, f[kSolidity]);
      radius = std::max(radius, std::abs(f[kRadius] / r - 1.0));

      img.setTo(kWhite);
      const double a = 60.0 + 140.0 * unit(rng), b = 30.0 + (a - 30.0) * 0.8 * unit(rng), t = 180.0 * unit(rng);
      draw_rect(img, 200 + 5 * unit(rng), 200 + 5 * unit(rng), a, b, t, kBlue);
      const auto box = seg.segment(img);
      ASSERT_EQ(box.objects.size(), 1u);
      const Eigen::VectorXd& g = box.objects[0].features;
      if (a / b > 1.05) angle = std::max(angle, angle_diff_deg(g[kRotation], t, 180.0));  // a square has no long side
      axes = std::max({axes, std::abs(g[kMaxAxis] / a - 1.0), std::abs(g[kMinAxis] / b - 1.0)});
    }
    std::cout << to_string(m) << ": discs r 20..80 px: worst area error " << 100 * area << " %, rectangularity "
              << rect << " from pi/4, solidity >= " << solid << ", radius error " << 100 * radius
              << " %; rectangles: worst angle error " << angle << " deg, axes " << 100 * axes << " %\n";
    EXPECT_LE(area, 0.02);
    EXPECT_LE(rect, 0.03);
    EXPECT_GT(solid, 0.97);
    EXPECT_LE(radius, 0.02);
    EXPECT_LE(angle, 1.0);
    EXPECT_LE(axes, 0.02);
  }
}

TEST(ImageSegmentation, FlatColorsGiveExactMeansAndZeroDeviation) {
  struct Case {
    cv::Scalar bgr;
    double h, s, v;
  };
  // HSV by hand: V = max, S = 255 (max − min) / max, H from the hexcone.
  const Case cases[] = {{{50, 100, 200}, 20.0, 255.0 * 150 / 200, 200.0},
                        {{200, 80, 30}, 240.0 - 60.0 * 50 / 170, 255.0 * 170 / 200, 200.0},
                        {{60, 180, 20}, 120.0 + 60.0 * 40 / 160, 255.0 * 160 / 180, 180.0},
                        {{255, 0, 255}, 300.0, 255.0, 255.0}};
  for (const Case& c : cases)
  for (const SegmentationMethod m : kMethods) {
    SCOPED_TRACE(to_string(m));
    cv::Mat img(200, 200, CV_8UC3, cv::Scalar(0, 0, 0));
    draw_rect(img, 100, 100, 80, 50, 20, c.bgr);
    // Each colour on black: rgb keeps what its strongest layer has over its weakest, hsv every saturated pixel.
    SegmentationParams p;
    p.method = m;
    const int hi = c.bgr[0] >= c.bgr[1] && c.bgr[0] >= c.bgr[2] ? 0 : c.bgr[1] >= c.bgr[2] ? 1 : 2;
    const int lo = c.bgr[0] <= c.bgr[1] && c.bgr[0] <= c.bgr[2] ? 0 : c.bgr[1] <= c.bgr[2] ? 1 : 2;
    const Channel bgr_channel[3] = {Channel::blue, Channel::green, Channel::red};
    p.rgb = {bgr_channel[hi], bgr_channel[lo], 1, 255, Band::pass};
    p.hsv = {0, 360, Band::pass, 1, 0};
    ImageSegmenter seg(p);
    const ImageSegmentation out = seg.segment(img);
    ASSERT_EQ(out.objects.size(), 1u);
    const Eigen::VectorXd& f = out.objects[0].features;
    EXPECT_DOUBLE_EQ(f[kRMean], c.bgr[2]);
    EXPECT_DOUBLE_EQ(f[kGMean], c.bgr[1]);
    EXPECT_DOUBLE_EQ(f[kBMean], c.bgr[0]);
    EXPECT_NEAR(f[kHMean], c.h, 1e-9);
    EXPECT_NEAR(f[kSMean], c.s, 1e-9);
    EXPECT_NEAR(f[kVMean], c.v, 1e-9);
    for (const auto i : {kRStd, kGStd, kBStd, kHStd, kSStd, kVStd}) EXPECT_EQ(f[i], 0.0) << image_feature_names()[i];
  }
}

TEST(ImageSegmentation, HueStatisticsAcrossRedAreCircularByDefaultAndLinearOnRequest) {
  // Left half hue 350°, right half hue 10°: one object straddling red.
  cv::Mat img(100, 200, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::rectangle(img, cv::Rect(50, 30, 50, 40), cv::Scalar(43, 0, 255), cv::FILLED);   // H = 360 − 60·43/255
  cv::rectangle(img, cv::Rect(100, 30, 50, 40), cv::Scalar(0, 43, 255), cv::FILLED);  // H = 60·43/255
  SegmentationParams p;
  p.rgb = {Channel::red, Channel::green, 100, 255, Band::pass};
  const double h = 60.0 * 43 / 255;
  {
    const auto out = ImageSegmenter(p).segment(img);
    ASSERT_EQ(out.objects.size(), 1u);
    EXPECT_NEAR(angle_diff_deg(out.objects[0].features[kHMean], 0.0, 360.0), 0.0, 1e-9);
    EXPECT_NEAR(out.objects[0].features[kHStd], std::sqrt(2.0 * (1.0 - std::cos(h * std::numbers::pi / 180))) * 180 / std::numbers::pi, 1e-9);
  }
  p.hue_statistics = HueStatistics::linear;
  {
    const auto out = ImageSegmenter(p).segment(img);
    ASSERT_EQ(out.objects.size(), 1u);
    EXPECT_NEAR(out.objects[0].features[kHMean], 180.0, 1e-9);
    EXPECT_NEAR(out.objects[0].features[kHStd], 180.0 - h, 1e-9);
  }
}

TEST(ImageSegmentation, TinyCannyObjectsHaveFiniteFeatures) {
  cv::Mat img(60, 60, CV_8UC3, cv::Scalar(0, 0, 0));
  img.at<cv::Vec3b>(20, 20) = cv::Vec3b(255, 255, 255);                            // one pixel
  cv::line(img, cv::Point(35, 10), cv::Point(50, 40), cv::Scalar(255, 255, 255));  // a one-pixel line
  SegmentationParams p;
  p.method = SegmentationMethod::canny;
  p.canny.blur_sigma_px = 0;
  p.morphology = Morphology::none;
  p.min_area_px = 0;
  const auto out = ImageSegmenter(p).segment(img);
  ASSERT_FALSE(out.objects.empty());
  for (const auto& o : out.objects) {
    EXPECT_TRUE(o.features.allFinite()) << o.features.transpose();
    EXPECT_GE(o.features[kMinAxis], 1.0);
    EXPECT_LE(o.features[kAspectRatio], 1.0);
  }
}

TEST(ImageSegmentation, HueDeviationStaysBoundedWhenHuesAreOpposite) {
  // Half red (0°), half cyan (180°): no mean direction; the deviation is at its bound, not unbounded.
  cv::Mat img(100, 200, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::rectangle(img, cv::Rect(50, 30, 50, 40), cv::Scalar(0, 0, 255), cv::FILLED);
  cv::rectangle(img, cv::Rect(100, 30, 50, 40), cv::Scalar(255, 255, 0), cv::FILLED);
  SegmentationParams p;
  p.method = SegmentationMethod::hsv_hue;
  p.hsv = {0, 360, Band::pass, 80, 0};
  const auto out = ImageSegmenter(p).segment(img);
  ASSERT_EQ(out.objects.size(), 1u);
  EXPECT_NEAR(out.objects[0].features[kHStd], std::sqrt(2.0) * 180.0 / std::numbers::pi, 1e-6);  // R = 0
  EXPECT_LE(out.objects[0].features[kHStd], image_feature_schema(200, 100)[kHStd].hi);
}

TEST(ImageSegmentation, RgbSubtractionBandPassFindsTheColorAndBandRejectRemovesTheBackground) {
  const cv::Mat img = three_color_scene();
  SegmentationParams p;  // default: B − G, pass [50, 255]
  auto out = ImageSegmenter(p).segment(img);
  ASSERT_EQ(out.objects.size(), 1u);
  EXPECT_NEAR(out.objects[0].pixel.x(), 80.0, 0.5);
  p.rgb.plus = Channel::red;
  p.rgb.minus = Channel::green;
  out = ImageSegmenter(p).segment(img);
  ASSERT_EQ(out.objects.size(), 1u);
  EXPECT_NEAR(out.objects[0].pixel.x(), 320.0, 0.5);
  // Background known: |B − G| of white is ~0, so rejecting [0, 20] of G − R keeps... only green here; use R − B
  // reject to drop the background (R − B = 0 on white) and keep the red object only.
  p.rgb.plus = Channel::green;
  p.rgb.minus = Channel::blue;
  p.rgb.lo = 0;
  p.rgb.hi = 20;
  p.rgb.band = Band::reject;
  out = ImageSegmenter(p).segment(img);
  ASSERT_EQ(out.objects.size(), 1u);
  EXPECT_NEAR(out.objects[0].pixel.x(), 200.0, 0.5);
}

TEST(ImageSegmentation, HsvHueBandsPassRejectAndWrapThroughRed) {
  const cv::Mat img = three_color_scene();
  SegmentationParams p;
  p.method = SegmentationMethod::hsv_hue;
  p.hsv.min_saturation = 60;
  p.hsv.lo_deg = 90;
  p.hsv.hi_deg = 150;
  auto out = ImageSegmenter(p).segment(img);
  ASSERT_EQ(out.objects.size(), 1u);
  EXPECT_NEAR(out.objects[0].pixel.x(), 200.0, 0.5);
  p.hsv.lo_deg = 340;  // wraps: 340..360 and 0..20
  p.hsv.hi_deg = 20;
  out = ImageSegmenter(p).segment(img);
  ASSERT_EQ(out.objects.size(), 1u);
  EXPECT_NEAR(out.objects[0].pixel.x(), 320.0, 0.5);
  p.hsv.band = Band::reject;  // everything saturated but red
  out = ImageSegmenter(p).segment(img);
  ASSERT_EQ(out.objects.size(), 2u);
  // Without the saturation guard, the white background (hue 0) is red to a pure hue filter.
  p.hsv.band = Band::pass;
  p.hsv.min_saturation = 0;
  out = ImageSegmenter(p).segment(img);
  ASSERT_FALSE(out.objects.empty());
  EXPECT_GT(out.objects[0].features[kArea], 0.5 * img.total());
}

TEST(ImageSegmentation, CannyFindsEveryObjectAndFillsItsContour) {
  const cv::Mat img = three_color_scene();
  SegmentationParams p;
  p.method = SegmentationMethod::canny;
  const auto out = ImageSegmenter(p).segment(img);
  ASSERT_EQ(out.objects.size(), 3u);
  EXPECT_NEAR(out.objects[0].features[kArea], std::numbers::pi * 35 * 35, 0.02 * std::numbers::pi * 35 * 35);
  EXPECT_NEAR(out.objects[1].features[kArea], 80.0 * 40.0, 0.02 * 80 * 40);
}

TEST(ImageSegmentation, ClosingKernelIsAPercentageOfTheImageAndJoinsNearbyPieces) {
  cv::Mat img(400, 600, CV_8UC3, kWhite);
  cv::rectangle(img, cv::Rect(100, 100, 100, 60), kBlue, cv::FILLED);
  cv::rectangle(img, cv::Rect(204, 100, 100, 60), kBlue, cv::FILLED);  // a 4-pixel gap
  SegmentationParams p;
  p.morphology = Morphology::none;
  EXPECT_EQ(ImageSegmenter(p).segment(img).objects.size(), 2u);
  p.morphology = Morphology::closing;
  p.kernel_percent = 1.0;  // 7 × 5 px (6 × 4 rounded to odd): bridges the 4-pixel horizontal gap
  EXPECT_EQ(ImageSegmenter(p).segment(img).objects.size(), 1u);
  p.kernel_percent = 0.5;  // 3 × 3 px: does not
  EXPECT_EQ(ImageSegmenter(p).segment(img).objects.size(), 2u);
  // Opening removes specks smaller than the element.
  cv::rectangle(img, cv::Rect(400, 300, 3, 3), kBlue, cv::FILLED);
  p.min_area_px = 0;
  p.kernel_percent = 1.0;
  const auto closed = ImageSegmenter(p).segment(img);
  EXPECT_EQ(closed.objects.size(), 2u);  // the rects joined, the speck kept
  auto near_speck = [](const ImageSegmentation& seg) {
    return std::count_if(seg.objects.begin(), seg.objects.end(),
                         [](const ImageObject& o) { return (o.pixel - Eigen::Vector2d(401, 301)).norm() < 3.0; });
  };
  EXPECT_EQ(near_speck(closed), 1);
  p.morphology = Morphology::opening;
  const auto opened = ImageSegmenter(p).segment(img);
  EXPECT_EQ(opened.objects.size(), 2u);  // the 3×3 speck is gone, the rects stay apart
  EXPECT_EQ(near_speck(opened), 0);
}

TEST(ImageSegmentation, MinimumAreaAndMaximumCountKeepTheLargest) {
  cv::Mat img(300, 400, CV_8UC3, kWhite);
  draw_disc(img, 60, 60, 10, kBlue);    // ~314 px
  draw_disc(img, 200, 100, 30, kBlue);  // ~2827 px
  draw_disc(img, 300, 200, 20, kBlue);  // ~1257 px
  SegmentationParams p;
  p.min_area_px = 500;
  auto out = ImageSegmenter(p).segment(img);
  ASSERT_EQ(out.objects.size(), 2u);
  EXPECT_GT(out.objects[0].features[kArea], out.objects[1].features[kArea]);
  p.min_area_px = 0;
  p.max_objects = 1;
  out = ImageSegmenter(p).segment(img);
  ASSERT_EQ(out.objects.size(), 1u);
  EXPECT_NEAR(out.objects[0].pixel.x(), 200.0, 0.5);
}

TEST(ImageSegmentation, BorderObjectsAreFlaggedAndGazeIsNearestTheCentre) {
  cv::Mat img(300, 400, CV_8UC3, kWhite);
  draw_disc(img, 10, 150, 30, kBlue);   // cut by the left edge
  draw_disc(img, 210, 140, 20, kBlue);  // near the centre (199.5, 149.5)
  draw_disc(img, 330, 60, 40, kBlue);
  const auto out = ImageSegmenter().segment(img);
  ASSERT_EQ(out.objects.size(), 3u);
  ASSERT_TRUE(out.gaze.has_value());
  EXPECT_NEAR(out.objects[*out.gaze].pixel.x(), 210.0, 0.5);
  int flagged = 0;
  for (const auto& o : out.objects) {
    flagged += o.touches_border;
    EXPECT_EQ(o.touches_border, o.pixel.x() < 50.0);
  }
  EXPECT_EQ(flagged, 1);
}

TEST(ImageSegmentation, AFrameWithoutObjectsIsAnEmptyResult) {
  const cv::Mat img(240, 320, CV_8UC3, kWhite);
  for (const SegmentationMethod m : kMethods) {
    ImageSegmenter seg(params_for(m));
    const auto out = seg.segment(img);
    EXPECT_TRUE(out.objects.empty());
    EXPECT_FALSE(out.gaze.has_value());
    EXPECT_EQ(out.width, 320);
    EXPECT_TRUE(to_json(out)["gaze"].is_null());
  }
}

TEST(ImageSegmentation, DepthAndIntrinsicsGiveCameraAndRobotFramePositions) {
  cv::Mat img(480, 640, CV_8UC3, kWhite);
  draw_disc(img, 400.0, 300.0, 25.0, kBlue);
  Frame frame;
  frame.bgr = img;
  frame.depth = cv::Mat(480, 640, CV_16UC1, cv::Scalar(1500));  // table at 1.5 m
  cv::circle(frame.depth, cv::Point(400, 300), 25, cv::Scalar(1200), cv::FILLED);  // object at 1.2 m
  frame.depth.at<std::uint16_t>(300, 400) = 0;  // a missing reading is ignored
  const PinholeIntrinsics k{525.0, 525.0, 319.5, 239.5};
  frame.intrinsics = k;
  Eigen::Isometry3d robot_from_camera = Eigen::Isometry3d::Identity();
  robot_from_camera.translate(Eigen::Vector3d(0.1, 0.0, 1.0));
  robot_from_camera.rotate(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()));
  frame.robot_from_camera = robot_from_camera;
  const auto out = ImageSegmenter().segment(frame);
  ASSERT_EQ(out.objects.size(), 1u);
  const ImageObject& o = out.objects[0];
  ASSERT_TRUE(o.depth_m && o.camera && o.robot);
  EXPECT_NEAR(*o.depth_m, 1.2, 1e-6);
  const Eigen::Vector3d expected_cam((o.pixel.x() - 319.5) * 1.2 / 525.0, (o.pixel.y() - 239.5) * 1.2 / 525.0, 1.2);
  EXPECT_LT((*o.camera - expected_cam).norm(), 1e-6);
  EXPECT_NEAR(o.camera->x(), (400.0 - 319.5) * 1.2 / 525.0, 1e-3);
  EXPECT_LT((*o.robot - robot_from_camera * expected_cam).norm(), 1e-6);
  EXPECT_NEAR(o.robot->z(), 1.0 - 1.2, 1e-6);  // the camera looks down from 1 m
  // Without intrinsics: depth but no camera point.
  frame.intrinsics.reset();
  const auto no_k = ImageSegmenter().segment(frame);
  EXPECT_TRUE(no_k.objects[0].depth_m.has_value());
  EXPECT_FALSE(no_k.objects[0].camera.has_value());
}

TEST(ImageSegmentation, ASegmenterReusedAcrossFramesGivesWhatAFreshOneGives) {
  // segment(frame, out) overwrites the previous frame's objects in place: nothing of them may survive (a depth,
  // a robot position, a longer contour, a surplus object). Frames alternate: six objects with depth, intrinsics
  // and a robot pose; three noisy objects without any of them.
  Frame with_depth;
  with_depth.bgr = test::six_object_frame();
  with_depth.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(0.8f));
  with_depth.intrinsics = PinholeIntrinsics{};
  with_depth.robot_from_camera = Eigen::Isometry3d::Identity();
  Frame plain;
  plain.bgr = cv::Mat(480, 640, CV_8UC3, cv::Scalar(200, 205, 210));
  draw_disc(plain.bgr, 200.5, 150.0, 60.0, cv::Scalar(210, 90, 40));
  draw_rect(plain.bgr, 450.0, 320.0, 140.0, 50.0, 25.0, cv::Scalar(210, 90, 40));
  draw_disc(plain.bgr, 90.0, 400.0, 25.0, cv::Scalar(210, 90, 40));
  plain.bgr = test::add_gaussian_noise(plain.bgr, 3.0, 11);
  for (const SegmentationMethod m : kMethods) {
    SCOPED_TRACE(to_string(m));
    ImageSegmenter reused(params_for(m));
    ImageSegmentation out;
    for (const Frame* f : {&with_depth, &plain, &with_depth, &plain, &plain}) {
      reused.segment(*f, out);
      const ImageSegmentation fresh = ImageSegmenter(params_for(m)).segment(*f);
      ASSERT_EQ(out.objects.size(), fresh.objects.size());
      EXPECT_EQ(out.objects.size(), f == &plain ? 3u : 6u);
      EXPECT_EQ(out.gaze, fresh.gaze);
      EXPECT_EQ(out.open_contours, fresh.open_contours);
      for (std::size_t k = 0; k < out.objects.size(); ++k) {
        const ImageObject &a = out.objects[k], &b = fresh.objects[k];
        EXPECT_EQ(a.features, b.features) << "object " << k;
        EXPECT_EQ(a.contour, b.contour) << "object " << k;
        EXPECT_EQ(a.pixel, b.pixel);
        EXPECT_EQ(a.touches_border, b.touches_border);
        EXPECT_EQ(a.depth_m, b.depth_m);
        EXPECT_EQ(a.metric_area_m2, b.metric_area_m2);
        EXPECT_EQ(a.camera.has_value(), b.camera.has_value());
        EXPECT_EQ(a.robot.has_value(), b.robot.has_value());
        EXPECT_EQ(a.depth_m.has_value(), f == &with_depth);
      }
    }
  }
}

TEST(ImageSegmentation, NoisyFramesKeepTheObjectsAndTheirColours) {
  // Gaussian noise of 3 levels per channel: every method finds the six objects, with the flat frame's geometry
  // to within the boundary pixels the noise moves, the flat frame's colour means, and a deviation that adds the
  // noise's variance (9) to the flat frame's.
  const cv::Mat flat = test::six_object_frame(), noisy = test::six_object_frame_noisy(3.0, 1);
  for (const SegmentationMethod m : kMethods) {
    SCOPED_TRACE(to_string(m));
    const ImageSegmentation a = ImageSegmenter(params_for(m)).segment(flat), b = ImageSegmenter(params_for(m)).segment(noisy);
    ASSERT_EQ(a.objects.size(), 6u);
    ASSERT_EQ(b.objects.size(), 6u);
    std::size_t blue = 0;
    for (std::size_t k = 0; k < 6; ++k) {
      SCOPED_TRACE(k);
      const Eigen::VectorXd &fa = a.objects[k].features, &fb = b.objects[k].features;
      EXPECT_NEAR(fb[kCentroidX], fa[kCentroidX], 0.5);
      EXPECT_NEAR(fb[kCentroidY], fa[kCentroidY], 0.5);
      EXPECT_NEAR(fb[kArea], fa[kArea], 0.03 * fa[kArea]);
      // The colours of the blue objects (Canny may also close a ring of the table between two of them, whose
      // inside is a few pixels).
      if (std::abs(fa[kBMean] - 210.0) > 1.0 || std::abs(fa[kRMean] - 40.0) > 1.0) continue;
      ++blue;
      EXPECT_NEAR(fb[kRMean], fa[kRMean], 1.0);
      EXPECT_NEAR(fb[kGMean], fa[kGMean], 1.0);
      EXPECT_NEAR(fb[kBMean], fa[kBMean], 1.0);
      EXPECT_NEAR(fb[kRStd], std::sqrt(fa[kRStd] * fa[kRStd] + 9.0), 0.5);
      EXPECT_NEAR(angle_diff_deg(fb[kHMean], fa[kHMean], 360.0), 0.0, 1.0);
      EXPECT_GT(fb[kHStd], fa[kHStd]);
    }
    EXPECT_GE(blue, 5u);
  }
}

// ---- bad input -----------------------------------------------------------------------------------------------------
TEST(ImageSegmentation, BadFramesGetClearErrors) {
  ImageSegmenter seg;
  Frame f;
  f.source = "cam.png";
  RIS_EXPECT_THROW_MSG(seg.segment(f), InputError, "cam.png", "empty");
  f.bgr = cv::Mat(10, 10, CV_8UC1, cv::Scalar(0));
  RIS_EXPECT_THROW_MSG(seg.segment(f), InputError, "CV_8UC1", "CV_8UC3");
  f.bgr = cv::Mat(10, 10, CV_8UC3, cv::Scalar(0, 0, 0));
  f.depth = cv::Mat(5, 5, CV_32FC1, cv::Scalar(1.0f));
  RIS_EXPECT_THROW_MSG(seg.segment(f), InputError, "5x5", "10x10");
  f.depth = cv::Mat(10, 10, CV_8UC1, cv::Scalar(1));
  RIS_EXPECT_THROW_MSG(seg.segment(f), InputError, "CV_32FC1");
}

TEST(ImageSegmentation, UnreadableImagesNameThePath) {
  test::TempDir dir;
  RIS_EXPECT_THROW_MSG(read_image((dir / "missing.png").string()), InputError, "missing.png", "does not exist");
  {
    std::ofstream(dir / "garbage.png") << "this is not a PNG";
  }
  RIS_EXPECT_THROW_MSG(read_image((dir / "garbage.png").string()), InputError, "garbage.png", "not an image");
  {
    std::ofstream(dir / "empty.jpg");
  }
  RIS_EXPECT_THROW_MSG(read_image((dir / "empty.jpg").string()), InputError, "empty.jpg");
  RIS_EXPECT_THROW_MSG(read_image(dir.path().string()), InputError, "directory");
  // A greyscale PNG is read as BGR.
  cv::imwrite((dir / "grey.png").string(), cv::Mat(8, 8, CV_8UC1, cv::Scalar(7)));
  const cv::Mat grey = read_image((dir / "grey.png").string());
  EXPECT_EQ(grey.type(), CV_8UC3);
  EXPECT_EQ(grey.at<cv::Vec3b>(3, 3), cv::Vec3b(7, 7, 7));
}

TEST(ImageSegmentation, AnAlphaChannelIsCompositedOverWhite) {
  test::TempDir dir;
  // Blue where opaque, a stored red where fully transparent, half-transparent black at the edge.
  cv::Mat bgra(20, 20, CV_8UC4, cv::Scalar(0, 0, 255, 0));
  bgra(cv::Rect(5, 5, 10, 10)).setTo(cv::Scalar(200, 80, 30, 255));
  bgra.at<cv::Vec4b>(0, 0) = cv::Vec4b(0, 0, 0, 128);
  const std::string path = (dir / "cutout.png").string();
  cv::imwrite(path, bgra);
  EXPECT_TRUE(may_have_alpha(path));
  const cv::Mat bgr = read_image(path);
  ASSERT_EQ(bgr.type(), CV_8UC3);
  EXPECT_EQ(bgr.at<cv::Vec3b>(10, 10), cv::Vec3b(200, 80, 30));
  EXPECT_EQ(bgr.at<cv::Vec3b>(19, 19), cv::Vec3b(255, 255, 255));  // not the stored red
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(127, 127, 127));
  // 16-bit and grey-with-alpha too; an opaque PNG and a JPEG are read as before.
  cv::Mat deep;
  bgra.convertTo(deep, CV_16UC4, 257.0);
  cv::imwrite((dir / "deep.png").string(), deep);
  EXPECT_EQ(read_image((dir / "deep.png").string()).at<cv::Vec3b>(19, 19), cv::Vec3b(255, 255, 255));
  cv::Mat opaque;
  cv::cvtColor(bgra, opaque, cv::COLOR_BGRA2BGR);
  cv::imwrite((dir / "opaque.png").string(), opaque);
  EXPECT_FALSE(may_have_alpha((dir / "opaque.png").string()));
  EXPECT_EQ(read_image((dir / "opaque.png").string()).at<cv::Vec3b>(19, 19), cv::Vec3b(0, 0, 255));
  cv::imwrite((dir / "photo.jpg").string(), opaque);
  EXPECT_FALSE(may_have_alpha((dir / "photo.jpg").string()));
}

TEST(ImageSegmentation, OpenCannyEdgesAreNoObjects) {
  // A dark square, and a shadow from x = 110 to the right border: Canny sees the square's outline and the
  // shadow's one edge, which runs from the top border to the bottom one and encloses nothing.
  cv::Mat img(120, 160, CV_8UC3, kWhite);
  cv::rectangle(img, cv::Rect(20, 20, 40, 40), cv::Scalar(30, 30, 30), cv::FILLED);
  img(cv::Rect(110, 0, 50, 120)).setTo(cv::Scalar(150, 150, 150));
  SegmentationParams p;
  p.method = SegmentationMethod::canny;
  p.canny.blur_sigma_px = 0;
  p.min_area_px = 20;
  const auto out = ImageSegmenter(p).segment(img);
  ASSERT_EQ(out.objects.size(), 1u);
  EXPECT_NEAR(out.objects[0].features[kArea], 40.0 * 40.0, 0.1 * 40 * 40);
  EXPECT_GT(out.objects[0].features[kSolidity], 0.9);
  EXPECT_EQ(out.open_contours, 1u);
  EXPECT_EQ(to_json(out)["open_contours"], 1);
}

TEST(SegmentationParams, ValidateNamesTheBadField) {
  SegmentationParams p;
  p.rgb.lo = 300;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "rgb.lo", "300");
  p = {};
  p.rgb.minus = Channel::blue;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "same layer", "blue");
  p = {};
  p.hsv.hi_deg = 400;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "hsv.hi_deg", "400");
  p = {};
  p.canny.aperture = 4;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "canny.aperture", "4");
  p = {};
  p.kernel_percent = std::nan("");
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "kernel_percent", "nan");
  p = {};
  p.min_area_px = -1;
  RIS_EXPECT_THROW_MSG(ImageSegmenter{p}, InputError, "min_area_px", "-1");
}

TEST(SegmentationParams, JsonRoundTripsAndRejectsUnknownFields) {
  const auto q = test::expect_json_round_trip<SegmentationParams>(
      {{"method", "hsv"},
       {"rgb", {{"plus", "red"}, {"minus", "blue"}, {"lo", 10}, {"hi", 200}, {"band", "reject"}}},
       {"hsv", {{"lo_deg", 340}, {"hi_deg", 20}, {"band", "reject"}, {"min_saturation", 50}, {"min_value", 30}}},
       {"canny", {{"low_threshold", 20}, {"high_threshold", 90}, {"aperture", 5}, {"blur_sigma_px", 0.0}}},
       {"morphology", "opening"}, {"kernel_percent", 2.5}, {"min_area_px", 12}, {"max_objects", 4},
       {"hue_statistics", "linear"}});
  EXPECT_EQ(q.method, SegmentationMethod::hsv_hue);
  EXPECT_EQ(q.rgb.plus, Channel::red);
  EXPECT_EQ(q.hue_statistics, HueStatistics::linear);
  EXPECT_EQ(q.max_objects, 4u);
  // Fields left out keep their defaults.
  EXPECT_EQ(SegmentationParams::from_json({{"method", "canny"}}).to_json()["rgb"], SegmentationParams{}.to_json()["rgb"]);
  RIS_EXPECT_THROW_MSG(SegmentationParams::from_json({{"methd", "canny"}}), InputError, "unknown field", "methd");
  RIS_EXPECT_THROW_MSG(SegmentationParams::from_json({{"method", "sobel"}}), InputError, "sobel", "rgb, hsv, canny or depth");
  RIS_EXPECT_THROW_MSG(SegmentationParams::from_json({{"rgb", {{"plus", "violet"}}}}), InputError, "violet",
                       "red, green or blue");
  RIS_EXPECT_THROW_MSG(SegmentationParams::from_json({{"hsv", {{"lo_deg", "low"}}}}), InputError, "hsv.lo_deg",
                       "number");
  RIS_EXPECT_THROW_MSG(SegmentationParams::from_json({{"max_objects", -2}}), InputError, "max_objects");
}

TEST(SegmentationParams, EveryPartRoundTripsThroughTheOneReader) {
  // The whole, every enum away from its default.
  SegmentationParams p;
  p.method = SegmentationMethod::depth;
  p.rgb = {Channel::green, Channel::red, 5, 250, Band::reject};
  p.hsv = {10, 300, Band::reject, 40, 20};
  p.canny = {10, 80, 7, 2.5};
  p.depth = {0.005, 1.5, 0.002, 50, 2, 0xFFFFFFFFFFFFFFFFULL};
  p.morphology = Morphology::none;
  p.kernel_percent = 3.0;
  p.min_area_px = 7;
  p.max_objects = 9;
  p.hue_statistics = HueStatistics::linear;
  const SegmentationParams q = SegmentationParams::from_json(p.to_json());
  EXPECT_EQ(q.to_json(), p.to_json());
  EXPECT_EQ(q.method, SegmentationMethod::depth);
  EXPECT_EQ(q.rgb.minus, Channel::red);
  EXPECT_EQ(q.hsv.band, Band::reject);
  EXPECT_EQ(q.canny.aperture, 7);
  EXPECT_EQ(q.depth.seed, 0xFFFFFFFFFFFFFFFFULL);
  EXPECT_EQ(q.morphology, Morphology::none);
  EXPECT_EQ(q.hue_statistics, HueStatistics::linear);
  EXPECT_EQ(q.to_json()["method"], "depth");
  // Each part on its own.
  EXPECT_EQ(RgbSubtractionParams::from_json(p.rgb.to_json()).to_json(), p.rgb.to_json());
  EXPECT_EQ(RgbSubtractionParams::from_json(p.rgb.to_json()).band, Band::reject);
  EXPECT_EQ(HsvHueParams::from_json(p.hsv.to_json()).to_json(), p.hsv.to_json());
  EXPECT_EQ(HsvHueParams::from_json(p.hsv.to_json()).hi_deg, 300.0);
  EXPECT_EQ(CannyParams::from_json(p.canny.to_json()).to_json(), p.canny.to_json());
  EXPECT_EQ(CannyParams::from_json(p.canny.to_json()).blur_sigma_px, 2.5);
  EXPECT_EQ(DepthPlaneParams::from_json(p.depth.to_json()).to_json(), p.depth.to_json());
  EXPECT_EQ(DepthPlaneParams::from_json(p.depth.to_json()).stride_px, 2);
  // The segmenter built from the read parameters segments as the one built from the originals.
  cv::Mat img(80, 100, CV_8UC3, kWhite);
  draw_rect(img, 40, 30, 30, 20, 0, kBlue);
  SegmentationParams hsv = params_for(SegmentationMethod::hsv_hue);
  ImageSegmenter a(hsv), b(SegmentationParams::from_json(hsv.to_json()));
  ASSERT_EQ(a.segment(img).objects.size(), 1u);
  EXPECT_EQ(b.segment(img).objects.at(0).features, a.segment(img).objects.at(0).features);
  // A wrong type and an unknown key name their path.
  RIS_EXPECT_THROW_MSG(SegmentationParams::from_json({{"depth", {{"stride_px", "4"}}}}), InputError,
                       "segmentation.depth.stride_px", "an integer in", "'4'");
  RIS_EXPECT_THROW_MSG(SegmentationParams::from_json({{"canny", {{"sigma", 1}}}}), InputError, "segmentation.canny.sigma",
                       "unknown field 'sigma'");
  RIS_EXPECT_THROW_MSG(SegmentationParams::from_json({{"morphology", "dilate"}}), InputError,
                       "segmentation.morphology", "closing, opening or none", "'dilate'");
  SegmentationParams grey;
  grey.grey_chroma = 300;
  RIS_EXPECT_THROW_MSG(grey.validate(), InputError, "grey_chroma = 300", "[0, 255]");
}

TEST(ImageSegmentation, SceneObjectsAreTheCandidatesWithWhatRecognitionNeeds) {
  ImageSegmentation seg;
  seg.width = 100, seg.height = 80;
  seg.objects.resize(3);
  for (std::size_t k = 0; k < 3; ++k)
    seg.objects[k].features = Eigen::VectorXd::Constant(kImageFeatureCount, double(k + 1));
  seg.objects[1].robot = Eigen::Vector3d(0.1, 0.2, 0.0);
  seg.objects[1].metric_area_m2 = 0.002;
  seg.objects[2].robot = Eigen::Vector3d(0.3, 0.2, 0.0);  // seen without depth: no metric area
  const auto all = scene_objects(seg, {"area", "h_mean"});
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[2].label, "#2");
  EXPECT_EQ(all[2].features, Eigen::Vector2d(3, 3));
  EXPECT_FALSE(all[0].position);
  std::vector<std::size_t> kept;
  const auto touchable = scene_objects(seg, {"metric_area", "area"}, true, &kept);
  ASSERT_EQ(touchable.size(), 1u);
  EXPECT_EQ(kept, std::vector<std::size_t>{1});
  EXPECT_EQ(touchable[0].features, Eigen::Vector2d(0.002, 2));
  EXPECT_EQ(*touchable[0].position, Eigen::Vector3d(0.1, 0.2, 0.0));
  EXPECT_EQ(scene_objects(seg, {"area"}, true).size(), 2u);
  RIS_EXPECT_THROW_MSG(scene_objects(ImageSegmentation{}, {"weight"}), InputError, "unknown feature 'weight'");
}

}  // namespace
}  // namespace ris::vision

namespace ris::vision {
namespace {

// The depth method on a synthetic RGB-D frame: a plane tilted 20° away from the camera with a 3 cm high block
// and a 1 mm sticker on it; uniform colour everywhere, so colour methods could not tell them apart.
TEST(DepthSegmentation, FindsWhatStandsOnATiltedPlaneWhateverItsColor) {
  const int w = 320, h = 240;
  const PinholeIntrinsics k = PinholeIntrinsics::from_fovy(w, h, 50.0);
  Frame frame;
  frame.bgr = cv::Mat(h, w, CV_8UC3, cv::Scalar(128, 128, 128));
  frame.depth = cv::Mat(h, w, CV_32FC1);
  frame.intrinsics = k;
  // Plane n·p + d = 0 with the camera 0.8 m away along its normal.
  const double tilt = 20.0 * std::numbers::pi / 180.0;
  const Eigen::Vector3d n(0.0, -std::sin(tilt), -std::cos(tilt));
  const double d = 0.8;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector3d ray = k.deproject(x, y, 1.0);
      double z = -d / n.dot(ray);  // on the plane
      const bool block = x >= 100 && x < 140 && y >= 100 && y < 140;
      const bool sticker = x >= 200 && x < 230 && y >= 60 && y < 90;
      if (block) z = -(d - 0.03) / n.dot(ray);  // 3 cm above the plane
      if (sticker) z = -(d - 0.001) / n.dot(ray);
      frame.depth.at<float>(y, x) = float(z);
    }
  SegmentationParams p;
  p.method = SegmentationMethod::depth;
  p.min_area_px = 20;
  ImageSegmenter segmenter(p);
  const ImageSegmentation seg = segmenter.segment(frame);
  ASSERT_EQ(seg.objects.size(), 1u) << "the 1 mm sticker is below min_height_m (2 mm)";
  EXPECT_NEAR(seg.objects[0].pixel.x(), 119.5, 0.6);
  EXPECT_NEAR(seg.objects[0].pixel.y(), 119.5, 0.6);
  EXPECT_NEAR(seg.objects[0].features[kArea], 1600.0, 80.0);
  ASSERT_TRUE(segmenter.support_plane());
  EXPECT_NEAR(segmenter.support_plane()->head<3>().dot(n), 1.0, 1e-6);  // the camera on the positive side
  EXPECT_NEAR((*segmenter.support_plane())[3], 0.8, 1e-4);
  // With a 0.5 mm threshold the sticker counts too.
  p.depth.min_height_m = 0.0005;
  EXPECT_EQ(ImageSegmenter(p).segment(frame).objects.size(), 2u);
  // A frame without depth is an error that says what is missing; one without any reading has no objects.
  Frame color_only;
  color_only.bgr = frame.bgr;
  color_only.source = "photo.png";
  RIS_EXPECT_THROW_MSG(segmenter.segment(color_only), InputError, "depth method", "photo.png", "no depth image");
  Frame no_k = frame;
  no_k.intrinsics.reset();
  RIS_EXPECT_THROW_MSG(segmenter.segment(no_k), InputError, "no intrinsics");
  Frame blind = frame;
  blind.depth = cv::Mat::zeros(h, w, CV_32FC1);
  EXPECT_TRUE(segmenter.segment(blind).objects.empty());
  EXPECT_FALSE(segmenter.support_plane());
  p.depth.min_height_m = -1;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "min_height_m");
  // JSON round trip of the depth fields.
  p.depth.min_height_m = 0.004;
  p.depth.seed = 7;
  EXPECT_EQ(SegmentationParams::from_json(p.to_json()).to_json(), p.to_json());
}

// Depth finds, colour outlines: thin dark tokens whose depth reads only in their middle (as a smoothed,
// dropout-prone sensor's does) get their whole colour outline, and two tokens side by side stay two.
TEST(DepthSegmentation, TheColourOutlineRestoresWhatTheDepthEroded) {
  const int w = 320, h = 240;
  const PinholeIntrinsics k = PinholeIntrinsics::from_fovy(w, h, 50.0);
  Frame frame;
  frame.bgr = cv::Mat(h, w, CV_8UC3, cv::Scalar(150, 160, 170));  // a beige table
  frame.depth = cv::Mat(h, w, CV_32FC1, cv::Scalar(0.8f));
  frame.intrinsics = k;
  // Three black squares of 30 × 30 px; the depth sees each 4 mm up only 4 px inside its edge. The second and
  // third are 3 px apart.
  const std::vector<cv::Rect> tokens = {{60, 60, 30, 30}, {160, 100, 30, 30}, {193, 100, 30, 30}};
  for (const auto& t : tokens) {
    frame.bgr(t).setTo(cv::Scalar(22, 24, 21));
    frame.depth(cv::Rect(t.x + 4, t.y + 4, t.width - 8, t.height - 8)).setTo(cv::Scalar(0.796f));
  }
  frame.depth.at<float>(50, 200) = 0.0f;  // a pixel without a reading, on the table
  SegmentationParams p;
  p.method = SegmentationMethod::depth;
  p.min_area_px = 20;
  p.morphology = Morphology::none;
  const ImageSegmentation eroded = ImageSegmenter(p).segment(frame);
  ASSERT_EQ(eroded.objects.size(), 3u);
  EXPECT_LT(eroded.objects[0].features[kArea], 600.0) << "the depth outline alone: about 22 × 22 px";
  p.depth.colour_outline_px = 5;
  const ImageSegmentation outlined = ImageSegmenter(p).segment(frame);
  ASSERT_EQ(outlined.objects.size(), 3u) << "the tokens 3 px apart stay apart";
  for (const auto& o : outlined.objects) {
    EXPECT_NEAR(o.features[kArea], 30.0 * 30.0, 70.0);
    EXPECT_GT(o.features[kRectangularity], 0.95);
  }
  // Too wide a band is an error that names the field.
  p.depth.colour_outline_px = 21;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "colour_outline_px = 21");
}

}  // namespace
}  // namespace ris::vision
