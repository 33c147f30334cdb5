#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <set>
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

// Runs MuJoCo: no warning may be left behind (sim_fixture.h).
class TabletopWorld : public test::MujocoTest {};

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

// Object names become MuJoCo element names in the MJCF: a scene that validates must compile
// (fuzz/regressions/fuzz_scene_json/name_*.json, box_named_j1.json).
TEST(TabletopScene, ObjectNamesThatWouldBreakTheMjcfAreRefused) {
  const nlohmann::json j = random_token_layout(4, 2).to_json();
  const auto with_name = [&](const char* list, const std::string& name) {
    nlohmann::json k = j;
    if (std::string(list) == "boxes") k["boxes"] = {{{"name", "crate"}, {"colour", "red"}, {"x", 0.1}, {"y", 0.1}}};
    k[list][0]["name"] = name;
    return k;
  };
  RIS_EXPECT_THROW_MSG(TabletopScene::from_json(with_name("tokens", "a\"b")), InputError, "token name 'a\"b'",
                       "ASCII letters");
  RIS_EXPECT_THROW_MSG(TabletopScene::from_json(with_name("tokens", "floor")), InputError, "'floor'", "world");
  RIS_EXPECT_THROW_MSG(TabletopScene::from_json(with_name("boxes", "j1")), InputError, "box name 'j1'", "joint");
  RIS_EXPECT_THROW_MSG(TabletopScene::from_json(with_name("boxes", "link3")), InputError, "'link3'", "arm");
  RIS_EXPECT_THROW_MSG(TabletopScene::from_json(with_name("tokens", "x_centre")), InputError, "'_centre'");
  RIS_EXPECT_THROW_MSG(TabletopScene::from_json(with_name("tokens", std::string(65, 'a'))), InputError, "64");
  // Names like these are fine, and the scene compiles.
  for (const char* name : {"j", "jam", "link", "red-disc.2", "J1x"}) {
    const TabletopScene ok = TabletopScene::from_json(with_name("boxes", name));
    EXPECT_NO_THROW(Model::from_xml(ok.mjcf())) << name;
  }
}

TEST(TabletopScene, EveryPartRoundTripsAndUnknownKeysInsideObjectsAreRejected) {
  const auto r = test::expect_json_round_trip<TabletopScene>(
      {{"table_height", 0.45}, {"camera_height", 0.9}, {"image_width", 320}, {"image_height", 240},
       {"arm_base_y", -0.55}, {"contacts", false}, {"timestep_s", 0.004},
       {"tokens", {{{"name", "blue_small_square"}, {"shape", "square"}, {"size", "small"}, {"colour", "blue"},
                    {"x", 0.1}, {"y", -0.05}, {"yaw_deg", 30.0}}}},
       {"boxes", {{{"name", "crate"}, {"colour", "yellow"}, {"x", -0.2}, {"y", 0.1}, {"yaw_deg", 0.0}, {"half_x", 0.03},
                   {"half_y", 0.03}, {"half_z", 0.05}, {"movable", false}, {"carried", true}}}},
       {"markers", {{{"name", "ball"}, {"colour", "red"}, {"x", 0.05}, {"y", 0.02}, {"z", 0.7}, {"radius_m", 0.03}}}},
       {"held", {{"name", "held_box"}, {"colour", "white"}, {"half_x", 0.02}}},
       {"lighting", {{"intensity", 1.5}, {"tilt_deg", 20.0}, {"azimuth_deg", 45.0}}}});
  const nlohmann::json j = r.to_json();
  ASSERT_EQ(r.tokens.size(), 1u);
  EXPECT_EQ(r.tokens[0].shape, TokenShape::square);
  EXPECT_EQ(r.tokens[0].size, TokenSize::small);
  EXPECT_EQ(r.boxes.at(0).carried, true);
  EXPECT_EQ(r.markers.at(0).z, 0.7);
  ASSERT_TRUE(r.held);
  EXPECT_EQ(r.held->name, "held_box");
  EXPECT_EQ(r.held->half_x, 0.02);
  EXPECT_EQ(r.lighting.tilt_deg, 20.0);
  EXPECT_EQ(TabletopScene::from_json(j).mjcf(), r.mjcf());  // the same model
  // The keys of the scene files stay as they were: the held box has no pose, tokens their shape and size names.
  EXPECT_EQ(j["held"], (nlohmann::json{{"name", "held_box"}, {"colour", "white"}, {"half_x", 0.02}, {"half_y", 0.03},
                                       {"half_z", 0.03}}));
  EXPECT_EQ(j["tokens"][0]["shape"], "square");
  EXPECT_EQ(j["tokens"][0]["size"], "small");
  EXPECT_TRUE(TabletopScene{}.to_json()["held"].is_null());
  EXPECT_FALSE(TabletopScene::from_json(TabletopScene{}.to_json()).held);
  // A scene file of a few fields reads over the defaults.
  const TabletopScene few = TabletopScene::from_json(nlohmann::json::parse(
      R"({"tokens": [{"name": "g", "shape": "square", "size": "large", "colour": "green", "x": 0, "y": 0}]})"));
  EXPECT_EQ(few.tokens.at(0).shape, TokenShape::square);
  EXPECT_EQ(few.table_height, TabletopScene{}.table_height);
  // Wrong types, missing required fields and unknown keys, also inside tokens, boxes, markers and held.
  nlohmann::json bad = j;
  bad["tokens"][0]["weight"] = 1;
  RIS_EXPECT_THROW_MSG(TabletopScene::from_json(bad), InputError, "scene.tokens[0].weight", "unknown field 'weight'");
  bad = j;
  bad["held"]["x"] = 0.1;
  RIS_EXPECT_THROW_MSG(TabletopScene::from_json(bad), InputError, "scene.held.x", "unknown field 'x'");
  bad = j;
  bad["boxes"][0].erase("y");
  RIS_EXPECT_THROW_MSG(TabletopScene::from_json(bad), InputError, "scene.boxes[0].y", "required");
  bad = j;
  bad["markers"][0]["radius_m"] = "big";
  RIS_EXPECT_THROW_MSG(TabletopScene::from_json(bad), InputError, "scene.markers[0].radius_m", "a number", "'big'");
  bad = j;
  bad["tokens"][0]["shape"] = "triangle";
  RIS_EXPECT_THROW_MSG(TabletopScene::from_json(bad), InputError, "scene.tokens[0].shape", "disc or square",
                       "'triangle'");
  bad = j;
  bad["image_width"] = 320.5;
  RIS_EXPECT_THROW_MSG(TabletopScene::from_json(bad), InputError, "scene.image_width", "an integer in", "320.5");
  bad = j;
  bad["lighting"]["colour"] = "warm";
  RIS_EXPECT_THROW_MSG(TabletopScene::from_json(bad), InputError, "scene.lighting.colour", "unknown field 'colour'");
}

TEST(ViewRandomization, JsonRoundTripsAndNamesBadFields) {
  const auto v = test::expect_json_round_trip<ViewRandomization>({{"camera_height_min_m", 0.6},
                                                                  {"camera_height_max_m", 1.0}, {"intensity_min", 0.5},
                                                                  {"intensity_max", 1.5}, {"tilt_max_deg", 20.0}});
  const ViewRandomization r = ViewRandomization::from_json(v.to_json());
  EXPECT_EQ(randomize_view({}, 3, r).to_json(), randomize_view({}, 3, v).to_json());
  RIS_EXPECT_THROW_MSG(ViewRandomization::from_json({{"tilt_max_deg", true}}), InputError, "view.tilt_max_deg",
                       "a number", "true");
  RIS_EXPECT_THROW_MSG(ViewRandomization::from_json({{"tilt_deg", 3}}), InputError, "view.tilt_deg",
                       "unknown field 'tilt_deg'");
  RIS_EXPECT_THROW_MSG(ViewRandomization::from_json({{"intensity_max", 3.0}}), InputError, "intensities");
}

TEST_F(TabletopWorld, BadMjcfGetsMujocosMessage) {
  RIS_EXPECT_THROW_MSG(Model::from_xml("<mujoco><worldbody><geom type=\"sphere\" size=\"-1\"/></worldbody></mujoco>"),
                       InputError, "MJCF");
  RIS_EXPECT_THROW_MSG(Model::from_file("/nonexistent/arm.xml"), InputError, "/nonexistent/arm.xml");
  const Model m = Model::from_xml(TabletopScene{}.mjcf());
  RIS_EXPECT_THROW_MSG(m.id(mjOBJ_CAMERA, "eye"), InputError, "camera", "'eye'");
}

TEST_F(TabletopWorld, TheCameraSeesTheTableAtItsDistanceInMetres) {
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
TEST_F(TabletopWorld, PerceivedTokenCentresAreWithinFiveMillimetresOfTheTruth) {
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
TEST_F(TabletopWorld, ColorSegmentationFindsTheColoredTokens) {
  vision::SegmentationParams colored;
  colored.method = vision::SegmentationMethod::hsv_hue;
  colored.hsv = {0, 360, vision::Band::pass, 80, 40};
  colored.min_area_px = 100;
  vision::ImageSegmenter segmenter(colored);
  const TabletopScene scene = random_token_layout(3, 10);
  const auto seen = segmenter.segment(render_scene(scene)).objects;
  const auto expected = std::count_if(scene.tokens.begin(), scene.tokens.end(),
                                      [](const Token& t) { return t.color != "white" && t.color != "black"; });
  EXPECT_EQ(seen.size(), std::size_t(expected));
}

TEST(TabletopScene, TheTokenTestLayoutHasTheTwentyTokensWithinReachShuffledBySeed) {
  const TabletopScene a = token_test_layout(1), b = token_test_layout(2);
  ASSERT_EQ(a.tokens.size(), 20u);
  std::set<std::string> names;
  for (const auto& t : a.tokens) {
    names.insert(t.name);
    const double reach = std::hypot(t.x, t.y - a.arm_base_y);
    EXPECT_GT(reach, 0.27) << t.name;
    EXPECT_LT(reach, 0.85) << t.name;
  }
  EXPECT_EQ(names.size(), 20u);
  EXPECT_NE(a.tokens[0].color + a.tokens[1].color, b.tokens[0].color + b.tokens[1].color) << "shuffled by seed";
  EXPECT_NE(a.camera_height, b.camera_height) << "the view too";
  EXPECT_EQ(token_test_layout(1).to_json(), a.to_json());
}

TEST(TabletopScene, ASceneSpecNamesALayoutWithItsSeedOrAFile) {
  // The named layouts are in the realistic world, their tokens free bodies.
  const auto realistic = [](TabletopScene s) {
    put_in_world(s, WorldKind::realistic);
    return s.to_json();
  };
  EXPECT_EQ(scene_from_spec("token-test:3").to_json(), realistic(token_test_layout(3)));
  EXPECT_EQ(scene_from_spec("token-test").to_json(), realistic(token_test_layout(1)));
  const TabletopScene r = scene_from_spec("random:4");
  EXPECT_EQ(r.tokens.size(), 6u);
  EXPECT_EQ(r.world, WorldKind::realistic);
  EXPECT_TRUE(r.free_tokens);
  EXPECT_EQ(r.to_json(), realistic(random_token_layout(4, 6, randomize_view(TabletopScene{}, 4))));
  RIS_EXPECT_THROW_MSG(scene_from_spec("random:x"), InputError, "scene 'random:x': expected random or random:SEED");
  RIS_EXPECT_THROW_MSG(scene_from_spec("token-test:"), InputError, "token-test:SEED");
  RIS_EXPECT_THROW_MSG(scene_from_spec("token-test:-1"), InputError, "non-negative integer seed");
  const test::TempDir dir;
  const std::string file = (dir / "scene.json").string();
  test::write_bytes(file, r.to_json().dump());
  EXPECT_EQ(scene_from_spec(file).to_json(), r.to_json());
  // A file that says its world keeps it; one that does not is realistic, with free tokens unless it says.
  TabletopScene ideal = r;
  put_in_world(ideal, WorldKind::ideal);
  EXPECT_FALSE(ideal.free_tokens);
  test::write_bytes(file, ideal.to_json().dump());
  EXPECT_EQ(scene_from_spec(file).to_json(), ideal.to_json());
  nlohmann::json unsaid = ideal.to_json();
  unsaid.erase("world");
  test::write_bytes(file, unsaid.dump());
  EXPECT_EQ(scene_from_spec(file).world, WorldKind::realistic);
  EXPECT_FALSE(scene_from_spec(file).free_tokens) << "the file says free_tokens: false";
  unsaid.erase("free_tokens");
  test::write_bytes(file, unsaid.dump());
  EXPECT_TRUE(scene_from_spec(file).free_tokens);
  RIS_EXPECT_THROW_MSG(scene_from_spec((dir / "none.json").string()), InputError, "none.json");
}

}  // namespace
}  // namespace ris::sim
