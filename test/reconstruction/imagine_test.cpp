#include "ris/reconstruction/imagine.h"

#include <gtest/gtest.h>

#include "ris/core/error.h"
#include "ris/inference/predictor_factory.h"
#include "ris/vision/image_features.h"
#include "ris/vision/image_segmentation.h"
#include "support/test_util.h"

namespace ris::reconstruction {
namespace {

// Two colours taught on a 100×100 image: the "top" objects high up, the "blue" ones blue.
grounding::SemanticPointCloud image_store() {
  grounding::SemanticPointCloud cloud(
      vision::image_feature_schema(100, 100).select({"centroid_x", "centroid_y", "area", "h_mean"}));
  cloud.push({"top", "red"}, Eigen::Vector4d(30, 20, 400, 0));
  cloud.push({"top", "green"}, Eigen::Vector4d(70, 22, 420, 120));
  cloud.push({"bottom", "blue"}, Eigen::Vector4d(50, 80, 380, 240));
  cloud.push({"bottom", "red"}, Eigen::Vector4d(40, 78, 410, 2));
  return cloud;
}

ReconstructionParams quick() {
  ReconstructionParams p;
  p.ga.max_generations = 5;
  p.two_level = false;
  return p;
}

TEST(Imagine, TheRobotPolicyDrawsWhatADrawingCanShow) {
  // Image features keep the image's canvas; a metric area becomes pixels on the sheet's.
  const CanvasPolicy robot = CanvasPolicy::robot(0.2, 0.2, 500.0);
  const auto schema = vision::object_feature_schema(640, 480).select({"metric_area", "rectangularity", "arc"});
  const Canvas canvas = imagination_canvas(schema, robot);
  const ShapeTarget target = imagination_target(schema, Eigen::Vector3d(0.0016, 0.8, 50.0), canvas, robot);
  EXPECT_EQ(canvas.width, 100);
  EXPECT_EQ(target.names, (std::vector<std::string>{"area", "rectangularity"})) << "the arc is in image pixels";
  EXPECT_NEAR(target.values[0], 400.0, 1e-9);
  EXPECT_NEAR(target.weights[0], 0.25 * 100 * 100 / 400.0, 1e-9) << "the area counts relative to the object's size";
  const auto image = vision::image_feature_schema(320, 240).select({"centroid_x", "centroid_y", "area"});
  EXPECT_EQ(imagination_canvas(image, robot).width, 320);
  const features::FeatureSchema nothing({{"weight", "kg", 0.0, 1.0, false}});
  RIS_EXPECT_THROW_MSG(imagination_target(nothing, Eigen::VectorXd::Zero(1), canvas, robot), InputError,
                       "imagine: the store's features say nothing a drawing can show");
}

TEST(Imagine, TheImagePolicyNeedsAStoreTaughtFromImages) {
  EXPECT_EQ(imagination_canvas(image_store().schema(), CanvasPolicy::image("ris imagine")).width, 100);
  const features::FeatureSchema spatial({{"x", "px", 0, 100, false}, {"y", "px", 0, 100, false}});
  RIS_EXPECT_THROW_MSG(imagination_canvas(spatial, CanvasPolicy::image("ris imagine")), InputError,
                       "not an image feature");
  // The spatial experiment's y points up: the names are right, the convention is not.
  const features::FeatureSchema y_up({{"centroid_x", "px", 0, 100, false}, {"centroid_y", "px", 0, 100, false}});
  RIS_EXPECT_THROW_MSG(imagination_canvas(y_up, CanvasPolicy::image("ris sim draw")), InputError, "ris sim draw: ",
                       "not the image feature");
  // Given: the canvas as it is, every feature in the target.
  const CanvasPolicy given = CanvasPolicy::given(64, 48);
  const Canvas c = imagination_canvas(spatial, given);
  EXPECT_EQ(c.width, 64);
  EXPECT_EQ(c.height, 48);
  EXPECT_EQ(imagination_target(spatial, Eigen::Vector2d(1, 2), c, given).names.size(), 2u);
}

TEST(Imagine, PredictsAndEvolvesAMentalImageOfTheWords) {
  const auto cloud = image_store();
  auto predictor = inference::make_predictor("contextual", {});
  const Imagination i = imagine(cloud, {"top", "blue"}, *predictor, CanvasPolicy::image("imagine"), quick());
  EXPECT_EQ(i.canvas.width, 100);
  EXPECT_EQ(i.target.names, (std::vector<std::string>{"centroid_x", "centroid_y", "area", "h_mean"}));
  EXPECT_EQ(i.target.values, i.prediction.point);
  EXPECT_EQ(i.result.names, i.target.names);
  EXPECT_GE(i.result.points.size(), 3u);
  EXPECT_EQ(i.result.image.cols, 100);
  // The same from the prediction itself.
  const Imagination j = imagine(cloud, i.prediction, CanvasPolicy::image("imagine"), quick());
  EXPECT_EQ(j.result.points, i.result.points) << "the same prediction and seed give the same mental image";
}

TEST(Imagine, TheCanvasIsCheckedBeforeTheWords) {
  grounding::SemanticPointCloud spatial(features::FeatureSchema({{"x", "px", 0, 100, false}}));
  spatial.push({"left"}, Eigen::VectorXd::Constant(1, 10.0));
  auto predictor = inference::make_predictor("basic", {});
  RIS_EXPECT_THROW_MSG(imagine(spatial, {"nonsense"}, *predictor, CanvasPolicy::image("ris imagine"), quick()),
                       InputError, "not an image feature");
  RIS_EXPECT_THROW_MSG(imagine(image_store(), {"purple"}, *predictor, CanvasPolicy::image("ris imagine"), quick()),
                       UnknownWordError, "purple");
}

}  // namespace
}  // namespace ris::reconstruction
