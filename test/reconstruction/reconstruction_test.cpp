#include "ris/reconstruction/reconstruction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "ris/core/error.h"
#include "ris/vision/image_features.h"
#include "ris/vision/image_segmentation.h"
#include "support/test_util.h"

namespace ris::reconstruction {
namespace {

const std::vector<std::string> kDrawing = {"centroid_y", "centroid_x", "h_mean", "v_mean", "aspect_ratio",
                                           "area", "rectangularity", "max_axis", "min_axis", "solidity", "arc", "radius"};

// The drawing experiment's 12 features of a polygon drawn on a black 100×100 canvas.
ShapeTarget target_of(const pagmo::vector_double& polygon, const cv::Scalar& bgr) {
  const Canvas canvas;
  cv::Mat img;
  render_shape(polygon, canvas, bgr, img);
  const Eigen::VectorXd all = measure_shape(img, canvas);
  ShapeTarget t;
  t.names = kDrawing;
  t.values = vision::image_feature_schema(100, 100).select(all, kDrawing);
  return t;
}

TEST(ShapeProblem, RenderedShapesRoundTripThroughThePerceptionCode) {
  const Canvas canvas{120, 90};
  cv::Mat img;
  const pagmo::vector_double square = {30, 20, 70, 20, 70, 60, 30, 60};
  render_shape(square, canvas, cv::Scalar(200, 60, 20), img);
  const Eigen::VectorXd f = measure_shape(img, canvas);
  ASSERT_EQ(f.size(), Eigen::Index{vision::kImageFeatureCount});
  // The same image through the perception segmenter gives the same features.
  vision::SegmentationParams p;
  p.method = vision::SegmentationMethod::hsv_hue;
  p.hsv = {0, 360, vision::Band::pass, 0, 1};
  p.morphology = vision::Morphology::none;
  const auto seen = vision::ImageSegmenter(p).segment(img);
  ASSERT_EQ(seen.objects.size(), 1u);
  EXPECT_EQ(f, seen.objects[0].features);
  EXPECT_NEAR(f[vision::kArea], 41.0 * 41.0, 1.0);  // corners at pixel centres 30..70
  EXPECT_NEAR(f[vision::kCentroidX], 50.0, 1e-9);
  EXPECT_NEAR(f[vision::kRectangularity], 1.0, 0.03);
  EXPECT_NEAR(f[vision::kHMean], vision::rgb_to_hsv(20, 60, 200).h, 1e-9);
  // The problem's fitness of the shape that made the target is 0.
  const ShapeProblem prob(target_of(square, cv::Scalar(200, 60, 20)), Canvas{}, 4, cv::Scalar(200, 60, 20));
  EXPECT_NEAR(prob.fitness(square)[0], 0.0, 1e-12);
  EXPECT_GT(prob.fitness({10, 10, 90, 10, 90, 30, 10, 30})[0], 0.1);
  // All points on one spot draw a single pixel: far from the target, but measured.
  EXPECT_GT(prob.fitness(pagmo::vector_double(8, 5.0))[0], 1.0);
  // A canvas without a shape measures as nothing.
  EXPECT_EQ(measure_shape(cv::Mat(90, 120, CV_8UC3, cv::Scalar(0, 0, 0)), canvas).size(), 0);
}

// Circularity tells a disc from a square, an octagon and a sliver; the spline through a shape's points passes
// through each and rounds the sides between, so that 8 points on a circle draw a circle.
TEST(ShapeProblem, TheSplineOutlineIsRoundThroughItsPointsAndCircularityMeasuresIt) {
  const Canvas canvas{200, 200};
  auto circularity = [&](const pagmo::vector_double& x, Outline outline) {
    cv::Mat img;
    render_shape(x, canvas, cv::Scalar(255, 255, 255), img, outline);
    return measure_shape(img, canvas)[vision::kCircularity];
  };
  pagmo::vector_double ring;
  for (int k = 0; k < 8; ++k) ring.push_back(100 + 60 * std::cos(k * M_PI / 4)), ring.push_back(100 + 60 * std::sin(k * M_PI / 4));
  cv::Mat disc(200, 200, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::circle(disc, {100, 100}, 60, cv::Scalar(255, 255, 255), cv::FILLED);
  const double of_disc = measure_shape(disc, canvas)[vision::kCircularity];
  EXPECT_GT(of_disc, 0.97);
  EXPECT_NEAR(circularity({40, 40, 160, 40, 160, 160, 40, 160}, Outline::polygon), M_PI / 4, 0.02);
  EXPECT_LT(circularity({20, 95, 180, 95, 180, 105, 20, 105}, Outline::polygon), 0.3);
  const double octagon = circularity(ring, Outline::polygon), spline = circularity(ring, Outline::spline);
  EXPECT_NEAR(octagon, M_PI / (8 * std::tan(M_PI / 8)), 0.02);  // a regular octagon's, 0.948
  EXPECT_GT(spline, octagon);
  EXPECT_NEAR(spline, of_disc, 0.02);
  // Through every point, kSplineSamples per span; the polygon outline is the corners themselves.
  const pagmo::vector_double square = {40, 40, 160, 40, 160, 160, 40, 160};
  const pagmo::vector_double s = outline_points(square, Outline::spline), corners = simple_polygon(square);
  ASSERT_EQ(s.size(), square.size() * kSplineSamples);
  for (std::size_t i = 0; i < corners.size(); i += 2) {
    EXPECT_NEAR(s[i * kSplineSamples], corners[i], 1e-9);
    EXPECT_NEAR(s[i * kSplineSamples + 1], corners[i + 1], 1e-9);
  }
  EXPECT_EQ(outline_points(square, Outline::polygon), corners);
  // Two points at one place give a corner, not a failure: the spline stays finite.
  for (const double v : outline_points({40, 40, 40, 40, 160, 40, 160, 160, 40, 160}, Outline::spline)) EXPECT_TRUE(std::isfinite(v));
}

TEST(Reconstruction, TheSplineOutlineImaginesARounderDiscThanThePolygon) {
  // A disc's shape features and its circularity, imagined with the spline through 8 points and with the
  // thesis' polygon of 8 corners (whose stroke is its corners).
  const Canvas canvas;
  cv::Mat disc(100, 100, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::circle(disc, {50, 50}, 35, cv::Scalar(40, 40, 200), cv::FILLED);
  const Eigen::VectorXd all = measure_shape(disc, canvas);
  ShapeTarget t;
  t.names = {"area", "aspect_ratio", "rectangularity", "solidity", "circularity"};
  t.values = vision::image_feature_schema(100, 100).select(all, t.names);
  ReconstructionParams p;
  p.seed = 3;
  p.outline = Outline::spline;
  const Reconstruction r = reconstruct(t, canvas, p);
  ASSERT_EQ(r.achieved.size(), 5);
  EXPECT_GE(r.achieved[4], 0.95) << "circularity of the imagined disc (an 8-point polygon is 0.948 at best)";
  EXPECT_EQ(r.corners.size(), 8u);
  EXPECT_EQ(r.points.size(), 8u * kSplineSamples) << "the stroke is the spline";
  EXPECT_EQ(r.outline, Outline::spline);
  p.outline = Outline::polygon;
  const Reconstruction polygon = reconstruct(t, canvas, p);
  std::cout << "imagined disc's circularity: spline " << r.achieved[4] << ", polygon " << polygon.achieved[4] << "\n";
  EXPECT_GT(r.achieved[4], polygon.achieved[4] + 0.01) << "the same 8 points, joined smoothly, are rounder";
  EXPECT_EQ(polygon.points, polygon.corners);
}

TEST(Reconstruction, ReachesAShapesFeaturesWithTheThesisGA) {
  // A blue rectangle at the bottom right of the canvas: its measured features are the target.
  const ShapeTarget target = target_of({55, 60, 90, 60, 90, 85, 55, 85}, cv::Scalar(220, 90, 20));
  ReconstructionParams params;
  params.seed = 3;
  const Reconstruction r = reconstruct(target, Canvas{}, params);
  EXPECT_LT(r.mean_error, 0.05) << features_json(r).dump(2);
  ASSERT_EQ(r.achieved.size(), Eigen::Index(kDrawing.size()));
  EXPECT_NEAR(r.achieved[1], target.values[1], 5.0);  // centroid x [px]
  EXPECT_NEAR(r.achieved[0], target.values[0], 5.0);  // centroid y
  EXPECT_GT(r.evaluations, 0u);
  EXPECT_EQ(r.image.size(), cv::Size(100, 100));
  // Same seed, same drawing, also with the fitness evaluated on every core.
  const Reconstruction again = reconstruct(target, Canvas{}, params);
  EXPECT_EQ(r.points, again.points);
  params.threads = 0;
  const Reconstruction threaded = reconstruct(target, Canvas{}, params);
  EXPECT_EQ(r.points, threaded.points);
  EXPECT_EQ(r.evaluations, threaded.evaluations);
}

TEST(Reconstruction, CmaesSolvesTheSameProblem) {
  const ShapeTarget target = target_of({20, 15, 45, 15, 45, 40, 20, 40}, cv::Scalar(30, 200, 40));
  ReconstructionParams params;
  params.optimizer = evolution::Optimizer::cmaes;
  const Reconstruction r = reconstruct(target, Canvas{}, params);
  EXPECT_LT(r.mean_error, 0.08) << features_json(r).dump(2);
  EXPECT_EQ(r.optimizer, evolution::Optimizer::cmaes);
}

TEST(Reconstruction, WritesTheMentalModelTheStrokeAndTheFeatures) {
  const ShapeTarget target = target_of({30, 30, 70, 30, 50, 70}, cv::Scalar(0, 0, 255));
  ReconstructionParams params;
  params.ga.max_generations = 20;
  const Reconstruction r = reconstruct(target, Canvas{}, params);
  test::TempDir dir;
  const std::string png = (dir / "model.png").string();
  write_reconstruction(r, png, DrawingSurface{0.3, 0.3, 0.05});
  EXPECT_FALSE(vision::read_image(png).empty());
  std::ifstream svg(dir / "model.svg");
  const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("<polygon points="), std::string::npos);
  EXPECT_NE(text.find("fill=\"rgb(255,0,0)\""), std::string::npos);
  std::ifstream stroke_file(dir / "model_stroke.json");
  const auto stroke = nlohmann::json::parse(stroke_file);
  ASSERT_EQ(stroke["pixels"].size(), r.points.size() + 1);
  EXPECT_EQ(stroke["pixels"].front(), stroke["pixels"].back());  // closed
  const double u = stroke["pixels"][0][0], v = stroke["pixels"][0][1];
  EXPECT_NEAR(stroke["metres"][0][0].get<double>(), u / 100.0 * 0.3, 1e-12);
  EXPECT_NEAR(stroke["metres"][0][1].get<double>(), (100.0 - v) / 100.0 * 0.3, 1e-12);
  EXPECT_EQ(stroke["metres"][0][2].get<double>(), 0.05);
  std::ifstream features_file(dir / "model_features.json");
  const auto features = nlohmann::json::parse(features_file);
  EXPECT_EQ(features["features"].size(), kDrawing.size());
  EXPECT_EQ(features["features"][0]["name"], "centroid_y");
  // A surface without area, or off any height, is named; nothing is written for it.
  RIS_EXPECT_THROW_MSG(write_reconstruction(r, (dir / "flat.png").string(), DrawingSurface{0.0, 0.3, 0.0}), InputError,
                       "drawing surface 0,0.3,0", "positive");
  EXPECT_FALSE(std::filesystem::exists(dir / "flat.png"));
  RIS_EXPECT_THROW_MSG(DrawingSurface({0.2, 0.2, NAN}).validate("--surface"), InputError, "--surface 0.2,0.2,nan");
  EXPECT_NO_THROW(DrawingSurface({0.2, 0.2, -0.1}).validate());
}

TEST(Reconstruction, BadTargetsAndParametersAreNamed) {
  ShapeTarget t;
  t.names = {"hue"};
  t.values = Eigen::VectorXd::Constant(1, 3.0);
  RIS_EXPECT_THROW_MSG(reconstruct(t, Canvas{}, {}), InputError, "'hue' is not an image feature");
  t.names = {"area"};
  t.values = Eigen::VectorXd::Constant(1, std::nan(""));
  RIS_EXPECT_THROW_MSG(reconstruct(t, Canvas{}, {}), InputError, "area", "not finite");
  ReconstructionParams p;
  p.points = 2;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "points = 2");
  RIS_EXPECT_THROW_MSG(evolution::parse_optimizer("de"), InputError, "'de'", "ga", "cmaes");
  RIS_EXPECT_THROW_MSG(ReconstructionParams::from_json({{"pop", 3}}), InputError, "unknown field 'pop'");
  const ReconstructionParams q = ReconstructionParams::from_json(ReconstructionParams{}.to_json());
  EXPECT_EQ(q.to_json(), ReconstructionParams{}.to_json());
}

TEST(ReconstructionParams, JsonRoundTripsAndNamesBadFields) {
  ReconstructionParams p;
  p.points = 6;
  p.two_level = false;
  p.small_canvas_px = 48;
  p.refine_stall_generations = 5;
  p.population = 40;
  p.optimizer = evolution::Optimizer::cmaes;
  p.ga.crossover = evolution::Crossover::uniform;
  p.ga.stall_generations = 9;
  p.cmaes_max_generations = 123;
  p.cmaes_sigma0 = 0.1;
  p.threads = 0;
  p.seed = 77;
  const ReconstructionParams q = ReconstructionParams::from_json(p.to_json());
  EXPECT_EQ(q.to_json(), p.to_json());
  EXPECT_EQ(q.points, 6);
  EXPECT_FALSE(q.two_level);
  EXPECT_EQ(q.optimizer, evolution::Optimizer::cmaes);
  EXPECT_EQ(q.ga.crossover, evolution::Crossover::uniform);
  EXPECT_EQ(q.ga.stall_generations, 9);
  EXPECT_EQ(q.cmaes_sigma0, 0.1);
  EXPECT_EQ(q.seed, 77u);
  EXPECT_EQ(p.to_json()["optimizer"], "cmaes");
  RIS_EXPECT_THROW_MSG(ReconstructionParams::from_json({{"two_level", 1}}), InputError,
                       "reconstruction.two_level: expected true or false, got 1");
  RIS_EXPECT_THROW_MSG(ReconstructionParams::from_json({{"ga", {{"seed", "x"}}}}), InputError,
                       "reconstruction.ga.seed: expected an integer in [0, ", "got 'x'");
  RIS_EXPECT_THROW_MSG(ReconstructionParams::from_json({{"pop", 3}}), InputError, "reconstruction.pop",
                       "unknown field 'pop'");
  RIS_EXPECT_THROW_MSG(ReconstructionParams::from_json({{"optimizer", "de"}}), InputError,
                       "reconstruction.optimizer: expected ga or cmaes, got 'de'");
}

}  // namespace
}  // namespace ris::reconstruction
