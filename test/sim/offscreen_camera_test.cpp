// The offscreen RGB-D camera, on a small scene of its own: rows top-down and BGR, metric depth with 0 where
// nothing is seen, the pose and intrinsics that place what it sees, the frame's source and time, lines drawn into
// the scene, and the errors. (tabletop_scene_test.cpp checks the tabletop's camera looking at the table.)
#include "ris/sim/offscreen_camera.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "ris/core/error.h"
#include "ris/sim/mujoco.h"
#include "sim/sim_fixture.h"
#include "support/test_util.h"

namespace ris::sim {
namespace {

// Runs MuJoCo: no warning may be left behind (sim_fixture.h).
class SimCamera : public test::MujocoTest {};

// A camera 1 m above three flat, matte tiles 2 cm thick (tops at z = 0.02): red towards +y, blue towards −y,
// green towards −x; nothing else, so the view's edges see nothing. The camera's axes are the world's: it looks
// down (its −z), with +y up in the image and +x to the right. The extent sets the depth range: 0.02 to 100 m.
const char* const kTiles = R"(<mujoco model="tiles">
  <compiler autolimits="true"/>
  <statistic extent="2" center="0 0 0.5"/>
  <visual>
    <global offwidth="320" offheight="240"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6" specular="0 0 0"/>
  </visual>
  <asset>
    <material name="matte" specular="0" shininess="0" reflectance="0"/>
  </asset>
  <worldbody>
    <geom name="red" type="box" pos="0 0.15 0.01" size="0.1 0.08 0.01" rgba="1 0 0 1" material="matte"/>
    <geom name="blue" type="box" pos="0 -0.15 0.01" size="0.1 0.08 0.01" rgba="0 0 1 1" material="matte"/>
    <geom name="green" type="box" pos="-0.26 0 0.01" size="0.06 0.05 0.01" rgba="0 1 0 1" material="matte"/>
    <camera name="top" pos="0 0 1" xyaxes="1 0 0 0 1 0" fovy="60"/>
  </worldbody>
</mujoco>
)";

// The pixel (column, row) at which the camera of `f` sees the world point `p`.
cv::Point pixel_of(const vision::Frame& f, const Eigen::Vector3d& p) {
  const Eigen::Vector3d c = f.robot_from_camera->inverse() * p;
  const Eigen::Vector2d px = f.intrinsics->project(c);
  return {static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y()))};
}

bool mostly(const cv::Vec3b& bgr, int channel) {
  for (int k = 0; k < 3; ++k)
    if (k != channel && bgr[k] * 2 >= bgr[channel]) return false;
  return bgr[channel] > 120;
}

TEST_F(SimCamera, RendersTheScenePlacedByItsPoseAndIntrinsics) {
  const Model model = Model::from_xml(kTiles);
  Data data(model);
  mj_forward(model.get(), data.get());
  OffscreenCamera camera(model, "top", 320, 240);
  EXPECT_EQ(camera.width(), 320);
  EXPECT_EQ(camera.height(), 240);
  // Square pixels, the principal point at the image centre, f from the vertical field of view.
  const double f = 120.0 / std::tan(30.0 * M_PI / 180.0);
  EXPECT_NEAR(camera.intrinsics().fy, f, 1e-9);
  EXPECT_NEAR(camera.intrinsics().fx, f, 1e-9);
  EXPECT_NEAR(camera.intrinsics().cx, 159.5, 1e-12);
  EXPECT_NEAR(camera.intrinsics().cy, 119.5, 1e-12);

  vision::Frame frame;
  camera.render(model, data, frame);
  ASSERT_EQ(frame.bgr.type(), CV_8UC3);
  ASSERT_EQ(frame.bgr.size(), cv::Size(320, 240));
  ASSERT_EQ(frame.depth.type(), CV_32FC1);
  ASSERT_EQ(frame.depth.size(), cv::Size(320, 240));
  ASSERT_TRUE(frame.intrinsics && frame.robot_from_camera);
  EXPECT_NEAR(frame.intrinsics->fy, f, 1e-9);
  // The pose: at (0, 0, 1) looking down, optical x = world x, optical y (down in the image) = world −y.
  const Eigen::Isometry3d& t = *frame.robot_from_camera;
  EXPECT_LT((t.translation() - Eigen::Vector3d(0.0, 0.0, 1.0)).norm(), 1e-9);
  EXPECT_LT((t.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(0, 0, -1)).norm(), 1e-9);
  EXPECT_LT((t.linear() * Eigen::Vector3d::UnitY() - Eigen::Vector3d(0, -1, 0)).norm(), 1e-9);
  EXPECT_NEAR(t.linear().determinant(), 1.0, 1e-9);

  // Each tile where its centre projects, in its colour (BGR), 0.98 m away; red above blue, green on the left.
  struct Tile {
    const char* name;
    Eigen::Vector3d top_centre;
    int channel;  // 0 blue, 1 green, 2 red
  };
  for (const Tile& tile : {Tile{"red", {0.0, 0.15, 0.02}, 2}, Tile{"blue", {0.0, -0.15, 0.02}, 0},
                           Tile{"green", {-0.26, 0.0, 0.02}, 1}}) {
    SCOPED_TRACE(tile.name);
    const cv::Point at = pixel_of(frame, tile.top_centre);
    ASSERT_TRUE(cv::Rect(0, 0, 320, 240).contains(at)) << at;
    const cv::Vec3b bgr = frame.bgr.at<cv::Vec3b>(at);
    EXPECT_TRUE(mostly(bgr, tile.channel)) << bgr;
    EXPECT_NEAR(frame.depth.at<float>(at), 0.98, 2e-3);
    // The camera-frame point deprojected from that pixel and its depth is the tile's centre.
    const Eigen::Vector3d seen = t * frame.intrinsics->deproject(at.x, at.y, frame.depth.at<float>(at));
    EXPECT_LT((seen - tile.top_centre).norm(), 0.005) << seen.transpose();
  }
  EXPECT_LT(pixel_of(frame, {0.0, 0.15, 0.02}).y, 120) << "+y is up in the image";
  EXPECT_GT(pixel_of(frame, {0.0, -0.15, 0.02}).y, 120);
  EXPECT_LT(pixel_of(frame, {-0.26, 0.0, 0.02}).x, 160) << "-x is left";
  // The view's corners and its centre (between the tiles) see nothing: depth 0.
  for (const cv::Point& p : {cv::Point(0, 0), cv::Point(319, 0), cv::Point(0, 239), cv::Point(319, 239),
                             cv::Point(160, 120)}) {
    EXPECT_EQ(frame.depth.at<float>(p), 0.0f) << p;
  }
  // Every reading is either nothing or within the range of the scene.
  double lo = 1e9, hi = 0.0;
  int readings = 0;
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      const float z = frame.depth.at<float>(v, u);
      ASSERT_TRUE(std::isfinite(z)) << u << ", " << v;
      if (z == 0.0f) continue;
      ++readings;
      lo = std::min(lo, static_cast<double>(z));
      hi = std::max(hi, static_cast<double>(z));
    }
  EXPECT_GT(readings, 3000);  // the tiles' tops: about 1440 + 1440 + 540 pixels
  EXPECT_GT(lo, 0.975);   // the tiles' tops at 0.98 m
  EXPECT_LT(hi, 1.0005);  // their sides down to the floor level, 1 m
  EXPECT_EQ(frame.source, "sim camera 'top'");
}

TEST_F(SimCamera, TheFrameCarriesTheSimulationTimeAndIsReused) {
  const Model model = Model::from_xml(kTiles);
  Data data(model);
  mj_forward(model.get(), data.get());
  OffscreenCamera camera(model, "top", 160, 120);
  vision::Frame frame;
  frame.bgr = cv::Mat(7, 5, CV_8UC3, cv::Scalar(1, 2, 3));  // another size: replaced
  frame.depth = cv::Mat(7, 5, CV_32FC1, cv::Scalar(9.0));
  data.get()->time = 1.25;
  camera.render(model, data, frame);
  EXPECT_EQ(frame.timestamp_s, 1.25);
  ASSERT_EQ(frame.bgr.size(), cv::Size(160, 120));
  ASSERT_EQ(frame.depth.size(), cv::Size(160, 120));
  EXPECT_EQ(frame.intrinsics->cx, 79.5);
  // The same state renders the same images.
  const cv::Mat bgr = frame.bgr.clone(), depth = frame.depth.clone();
  data.get()->time = 2.5;
  camera.render(model, data, frame);
  EXPECT_EQ(frame.timestamp_s, 2.5);
  EXPECT_EQ(cv::norm(frame.bgr, bgr, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(frame.depth, depth, cv::NORM_INF), 0.0);
}

TEST_F(SimCamera, LinesAreDrawnIntoTheScene) {
  const Model model = Model::from_xml(kTiles);
  Data data(model);
  mj_forward(model.get(), data.get());
  OffscreenCamera camera(model, "top", 320, 240);
  vision::Frame plain, lined;
  camera.render(model, data, plain);
  // A black line 2 cm wide across the red tile, 1 cm above it.
  const std::vector<std::vector<Eigen::Vector3d>> ink = {{{-0.08, 0.15, 0.03}, {0.08, 0.15, 0.03}}};
  SceneLines lines;
  lines.polylines = &ink;
  lines.rgba = {0.0f, 0.0f, 0.0f, 1.0f};
  lines.radius_m = 0.01;
  camera.render(model, data, lined, lines);
  const cv::Point at = pixel_of(plain, {0.0, 0.15, 0.02});
  EXPECT_TRUE(mostly(plain.bgr.at<cv::Vec3b>(at), 2)) << "red without the line";
  const cv::Vec3b ink_colour = lined.bgr.at<cv::Vec3b>(at);
  EXPECT_LT(ink_colour[0] + ink_colour[1] + ink_colour[2], 3 * 80) << "dark with it: " << ink_colour;
  EXPECT_LT(lined.depth.at<float>(at), plain.depth.at<float>(at) - 0.015f) << "the line stands above the tile";
  // Away from the line nothing changed.
  const cv::Point blue = pixel_of(plain, {0.0, -0.15, 0.02});
  EXPECT_EQ(lined.bgr.at<cv::Vec3b>(blue), plain.bgr.at<cv::Vec3b>(blue));
  EXPECT_EQ(lined.depth.at<float>(blue), plain.depth.at<float>(blue));
  // No polylines: the plain image.
  vision::Frame none;
  camera.render(model, data, none, SceneLines{});
  EXPECT_EQ(cv::norm(none.bgr, plain.bgr, cv::NORM_INF), 0.0);
}

TEST_F(SimCamera, AddLinesAppendsOneCapsulePerSegmentWhileThereIsRoom) {
  const Model model = Model::from_xml(kTiles);
  mjvScene scene;
  mjv_defaultScene(&scene);
  mjv_makeScene(model.get(), &scene, 4);
  ASSERT_EQ(scene.maxgeom, 4);
  ASSERT_EQ(scene.ngeom, 0);
  // Three points, the middle one repeated: two segments, the zero-length one skipped.
  const std::vector<std::vector<Eigen::Vector3d>> ink = {
      {{0.0, 0.0, 0.5}, {0.2, 0.0, 0.5}, {0.2, 0.0, 0.5}, {0.2, 0.1, 0.5}}, {{0.5, 0.5, 0.5}}};
  SceneLines lines;
  lines.polylines = &ink;
  lines.rgba = {0.1f, 0.2f, 0.3f, 1.0f};
  lines.radius_m = 0.004;
  add_lines(scene, lines);
  ASSERT_EQ(scene.ngeom, 2);
  const mjvGeom& first = scene.geoms[0];
  EXPECT_EQ(first.type, mjGEOM_CAPSULE);
  EXPECT_EQ(first.category, mjCAT_DECOR);
  EXPECT_FLOAT_EQ(first.size[0], 0.004f);
  EXPECT_NEAR(first.size[2], 0.1, 1e-6);  // half the segment's length
  EXPECT_NEAR(first.pos[0], 0.1, 1e-6);   // at its middle
  EXPECT_NEAR(first.pos[2], 0.5, 1e-6);
  for (int k = 0; k < 4; ++k) EXPECT_FLOAT_EQ(first.rgba[k], lines.rgba[static_cast<std::size_t>(k)]) << k;
  EXPECT_NEAR(scene.geoms[1].pos[1], 0.05, 1e-6);
  EXPECT_NEAR(scene.geoms[1].size[2], 0.05, 1e-6);

  // Then only as many as the scene has room for.
  add_lines(scene, lines);
  EXPECT_EQ(scene.ngeom, 4);
  add_lines(scene, lines);
  EXPECT_EQ(scene.ngeom, 4);
  // Nothing without polylines.
  scene.ngeom = 0;
  add_lines(scene, SceneLines{});
  EXPECT_EQ(scene.ngeom, 0);
  mjv_freeScene(&scene);
}

TEST_F(SimCamera, AnUnknownCameraOrABadSizeIsNamed) {
  const Model model = Model::from_xml(kTiles);
  RIS_EXPECT_THROW_MSG(OffscreenCamera(model, "eye"), InputError, "camera", "'eye'");
  // The default 640 × 480 does not fit this model's 320 × 240 offscreen buffer.
  RIS_EXPECT_THROW_MSG(OffscreenCamera(model, "top"), InputError, "640x480", "320x240");
  RIS_EXPECT_THROW_MSG(OffscreenCamera(model, "top", 321, 240), InputError, "321x240", "offwidth offheight");
  RIS_EXPECT_THROW_MSG(OffscreenCamera(model, "top", 0, 240), InputError, "0x240", "must be positive");
  RIS_EXPECT_THROW_MSG(OffscreenCamera(model, "top", 320, -1), InputError, "320x-1");
}

}  // namespace
}  // namespace ris::sim
