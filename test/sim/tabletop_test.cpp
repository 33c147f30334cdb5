#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <opencv2/imgproc.hpp>
#include <nlohmann/json.hpp>

#include "ris/core/error.h"
#include "ris/sim/offscreen_camera.h"
#include "ris/sim/tabletop_scene.h"
#include "ris/sim/world.h"
#include "ris/vision/image_segmentation.h"
#include "sim/sim_fixture.h"
#include "support/test_util.h"

namespace ris::sim {
namespace {

using test::MujocoTest;

// One frame of the scene's camera, the simulation at rest.
vision::Frame render_scene(const TabletopScene& scene) {
  const Model model = Model::from_xml(scene.mjcf());
  Data data(model);
  mj_forward(model.get(), data.get());
  OffscreenCamera camera(model, "rgbd");
  vision::Frame frame;
  camera.render(model, data, frame);
  return frame;
}

TEST(TabletopScene, JsonRoundTripsAndBadScenesAreNamed) {
  const TabletopScene s = random_token_layout(4, 8);
  ASSERT_EQ(s.tokens.size(), 8u);
  const TabletopScene t = TabletopScene::from_json(s.to_json());
  EXPECT_EQ(t.to_json(), s.to_json());
  EXPECT_EQ(random_token_layout(4, 8).to_json(), s.to_json());  // seeded
  EXPECT_NE(random_token_layout(5, 8).to_json(), s.to_json());
  nlohmann::json j = s.to_json();
  j["tokens"][0]["colour"] = "purple";
  RIS_EXPECT_THROW_MSG(TabletopScene::from_json(j), InputError, "purple");
  j = s.to_json();
  j["tokens"][1]["x"] = 2.0;
  RIS_EXPECT_THROW_MSG(TabletopScene::from_json(j), InputError, "not on the table");
  j = s.to_json();
  j["camera"] = 1;
  RIS_EXPECT_THROW_MSG(TabletopScene::from_json(j), InputError, "unknown field 'camera'");
  RIS_EXPECT_THROW_MSG(random_token_layout(1, 40), InputError, "40 tokens");
}

TEST_F(MujocoTest, BadMjcfGetsMujocosMessage) {
  RIS_EXPECT_THROW_MSG(Model::from_xml("<mujoco><worldbody><geom type=\"sphere\" size=\"-1\"/></worldbody></mujoco>"),
                       InputError, "MJCF");
  RIS_EXPECT_THROW_MSG(Model::from_file("/nonexistent/arm.xml"), InputError, "/nonexistent/arm.xml");
  const Model m = Model::from_xml(TabletopScene{}.mjcf());
  RIS_EXPECT_THROW_MSG(m.id(mjOBJ_CAMERA, "eye"), InputError, "camera", "'eye'");
}

TEST_F(MujocoTest, TheCameraSeesTheTableAtItsDistanceInMetres) {
  TabletopScene scene;
  const Model model = Model::from_xml(scene.mjcf());
  Data data(model);
  mj_forward(model.get(), data.get());
  OffscreenCamera camera(model, "rgbd", 640, 480);
  vision::Frame frame;
  camera.render(model, data, frame);
  ASSERT_EQ(frame.bgr.size(), cv::Size(640, 480));
  ASSERT_EQ(frame.depth.type(), CV_32FC1);
  EXPECT_NEAR(frame.depth.at<float>(240, 320), scene.camera_height, 1e-3);
  EXPECT_NEAR(frame.depth.at<float>(10, 10), scene.camera_height, 1e-3);  // the table fills the view
  ASSERT_TRUE(frame.intrinsics && frame.robot_from_camera);
  EXPECT_NEAR(frame.intrinsics->fy, 240.0 / std::tan(22.5 * M_PI / 180.0), 1e-9);
  // The optical axis points down at the table; image right is world +x, image down is world −y.
  const Eigen::Isometry3d& t = *frame.robot_from_camera;
  EXPECT_LT((t.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(0, 0, -1)).norm(), 1e-9);
  EXPECT_LT((t.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d(1, 0, 0)).norm(), 1e-9);
  EXPECT_LT((t.linear() * Eigen::Vector3d::UnitY() - Eigen::Vector3d(0, -1, 0)).norm(), 1e-9);
  RIS_EXPECT_THROW_MSG(OffscreenCamera(model, "rgbd", 1280, 960), InputError, "1280x960", "640x480");
}

// Perception in the loop: rendered tokens, segmented by the vision component (what stands on the table, from
// depth), deprojected with the camera's depth, intrinsics and pose, against the simulator's ground truth, over
// layouts with random camera heights and lighting.
TEST_F(MujocoTest, PerceivedTokenCentresAreWithinFiveMillimetresOfTheTruth) {
  vision::ImageSegmenter segmenter(tabletop_segmentation());
  double worst = 0.0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const TabletopScene scene = random_token_layout(seed, 8, randomize_view(TabletopScene{}, seed));
    const std::vector<vision::ImageObject> seen = segmenter.segment(render_scene(scene)).objects;
    ASSERT_EQ(seen.size(), scene.tokens.size()) << "seed " << seed;
    for (const Token& t : scene.tokens) {
      const Eigen::Vector3d truth = scene.token_top(t);
      double best = INFINITY;
      for (const auto& o : seen) {
        ASSERT_TRUE(o.robot.has_value());
        best = std::min(best, (*o.robot - truth).norm());
      }
      EXPECT_LT(best, 0.005) << t.name << " seed " << seed;
      worst = std::max(worst, best);
    }
  }
  std::cout << "worst perceived token centre error over 10 layouts: " << 1000.0 * worst << " mm\n";
}

// The thesis' colour methods see the coloured tokens too: an HSV saturation pass finds every token but the
// white and black ones.
TEST_F(MujocoTest, ColourSegmentationFindsTheColouredTokens) {
  vision::SegmentationParams coloured;
  coloured.method = vision::SegmentationMethod::hsv_hue;
  coloured.hsv = {0, 360, vision::Band::pass, 80, 40};
  coloured.min_area_px = 100;
  vision::ImageSegmenter segmenter(coloured);
  const TabletopScene scene = random_token_layout(3, 10);
  const auto seen = segmenter.segment(render_scene(scene)).objects;
  const auto expected = std::count_if(scene.tokens.begin(), scene.tokens.end(),
                                      [](const Token& t) { return t.colour != "white" && t.colour != "black"; });
  EXPECT_EQ(seen.size(), std::size_t(expected));
}

}  // namespace
}  // namespace ris::sim
