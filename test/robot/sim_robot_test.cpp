// The whole robot in the simulated world: grounding from the gaze, touching by prediction and recognition,
// imagining and drawing, and the errors a person can cause.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "ris/core/error.h"
#include "ris/dialogue/state_machine.h"
#include "ris/inference/predictor_factory.h"
#include "ris/robot/sim_robot.h"
#include "ris/vision/image_features.h"
#include "sim/sim_fixture.h"
#include "support/test_util.h"

namespace ris::robot {
namespace {

using test::TempDir;

class SimRobotTest : public test::MujocoTest {};

sim::Token token(const std::string& color, sim::TokenSize size, sim::TokenShape shape, double x, double y) {
  sim::Token t;
  t.color = color;
  t.size = size;
  t.shape = shape;
  t.name = sim::default_token_name(t);
  t.x = x;
  t.y = y;
  return t;
}

// A scene with one token under the camera (what "this is ..." grounds), at the given camera height.
sim::TabletopScene shown(const sim::Token& t, double camera_height) {
  sim::TabletopScene s;
  s.camera_height = camera_height;
  sim::Token u = t;
  u.x = 0.01, u.y = -0.02;
  s.tokens = {u};
  return s;
}

TEST_F(SimRobotTest, MetricAreaKeepsATokensSizeAtAnyDistance) {
  const sim::Token t = token("green", sim::TokenSize::large, sim::TokenShape::square, 0, 0);
  for (const double h : {0.55, 0.8, 1.0}) {
    sim::SimWorld world(shown(t, h));
    vision::ImageSegmenter seg(sim::tabletop_segmentation());
    const Perception p = perceive(world, seg);
    ASSERT_TRUE(p.seg.gaze);
    const auto& o = p.seg.objects[*p.seg.gaze];
    ASSERT_TRUE(o.metric_area_m2);
    EXPECT_NEAR(*o.metric_area_m2, 0.06 * 0.06, 0.06 * 0.06 * 0.04) << "camera at " << h << " m";
    EXPECT_EQ(p.truth[*p.seg.gaze], t.name);
    const Eigen::VectorXd f = vision::object_features(p.seg, *p.seg.gaze, token_features());
    ASSERT_EQ(f.size(), 8);
    EXPECT_NEAR(f[1], 1.0, 0.03) << "a square's rectangularity";
  }
  vision::ImageSegmentation none;
  none.width = 64, none.height = 48;
  none.objects.resize(1);
  none.objects[0].features = Eigen::VectorXd::Zero(vision::kImageFeatureCount);
  RIS_EXPECT_THROW_MSG(vision::object_features(none, 0, {"metric_area"}), InputError, "depth");
  RIS_EXPECT_THROW_MSG(vision::object_features(none, 0, {"weight"}), InputError, "'weight'");
  RIS_EXPECT_THROW_MSG(vision::object_features(none, 3, {"area"}), InputError, "object 3");
  // Seen without depth is an outcome a caller can ask about, not an error it has to catch.
  EXPECT_FALSE(vision::has_features(none, 0, {"area", "metric_area"}));
  EXPECT_TRUE(vision::has_features(none, 0, {"area", "h_mean"}));
  none.objects[0].metric_area_m2 = 0.001;
  EXPECT_TRUE(vision::has_features(none, 0, {"metric_area"}));
}

TEST_F(SimRobotTest, LearnsFromTheGazeTouchesWhatTheWordsDescribeAndSaysWhyNot) {
  const TempDir dir;
  grounding::Store store(dir.path() / "k.db");
  auto predictor = inference::make_predictor("contextual");
  const std::vector<sim::Token> tokens = {
      token("red", sim::TokenSize::large, sim::TokenShape::disc, -0.12, 0.05),
      token("red", sim::TokenSize::small, sim::TokenShape::square, 0.0, 0.05),
      token("green", sim::TokenSize::large, sim::TokenShape::square, 0.12, 0.05),
      token("green", sim::TokenSize::small, sim::TokenShape::disc, 0.0, -0.08),
  };
  sim::TabletopScene table;
  table.tokens = tokens;
  sim::SimWorld world(table);
  SimRobot robot(world, store, *predictor);
  // Nothing known yet.
  EXPECT_FALSE(robot.touch({{"red"}}).ok);
  EXPECT_FALSE(robot.imagine({"red"}).ok);
  // Each token shown alone at its own distance.
  double h = 0.6;
  for (const auto& t : tokens) {
    sim::SimWorld view(shown(t, h += 0.1));
    robot.set_world(view);
    const dialogue::Outcome o = robot.teach(sim::token_words(t));
    EXPECT_TRUE(o.ok) << o.report;
  }
  EXPECT_EQ(store.cloud().pushes().size(), tokens.size());
  EXPECT_EQ(store.cloud().word_count(), 6u);  // red green large small circle square
  robot.set_world(world);
  // Combinations never shown together: "red circle" (only the large one), "small circle" and "green square".
  const dialogue::Outcome o = robot.touch({{"red", "circle"}, {"green", "square"}});
  ASSERT_TRUE(o.ok) << o.report;
  ASSERT_EQ(robot.last_touch().size(), 2u);
  EXPECT_EQ(robot.last_touch()[0].touched, "red_large_disc");
  EXPECT_EQ(robot.last_touch()[1].touched, "green_large_square");
  EXPECT_EQ(robot.last_touch()[0].perception.truth[robot.last_touch()[0].ranking.matches[0].index], "red_large_disc");
  // The second presentation touches the next-ranked object.
  const dialogue::Outcome again = robot.touch_next(0);
  EXPECT_TRUE(again.ok) << again.report;
  EXPECT_NE(robot.last_touch()[0].touched, "red_large_disc");
  EXPECT_FALSE(robot.last_touch()[0].touched.empty()) << "the fingertip met the next-ranked token";
  EXPECT_EQ(robot.last_touch()[0].rank, 1u);
  RIS_EXPECT_THROW_MSG(robot.touch_next(5), InputError, "touch_next(5)");
  // An unknown word is said, with the nearest known ones; nothing moves.
  const dialogue::Outcome unknown = robot.touch({{"blue", "circle"}});
  EXPECT_FALSE(unknown.ok);
  EXPECT_NE(unknown.report.find("blue"), std::string::npos) << unknown.report;
  EXPECT_TRUE(robot.last_touch().empty());
  // An empty table: nothing to touch or name.
  sim::SimWorld empty{sim::TabletopScene{}};
  robot.set_world(empty);
  EXPECT_EQ(robot.touch({{"red"}}).report, "I see nothing to touch");
  EXPECT_EQ(robot.teach({"red"}).report, "I see nothing to name");
  EXPECT_EQ(store.cloud().pushes().size(), tokens.size()) << "a failed teaching pushes nothing";
  // It imagines the one it was never shown and draws it there.
  const dialogue::Outcome imagined = robot.imagine({"small", "green", "square"});
  ASSERT_TRUE(imagined.ok) << imagined.report;
  ASSERT_TRUE(robot.last_drawing());
  const auto& m = robot.last_drawing()->mental;
  EXPECT_EQ(robot.last_drawing()->drawn.status, sim::ActionStatus::done);
  const auto area = std::find(m.names.begin(), m.names.end(), "area") - m.names.begin();
  ASSERT_LT(std::size_t(area), m.names.size());
  EXPECT_NEAR(m.achieved[area], m.target[area], 0.25 * m.target[area]) << "the imagined size";
  EXPECT_NEAR(m.target[area], 0.04 * 0.04 * 500 * 500, 0.3 * 0.04 * 0.04 * 500 * 500) << "a small square at 500 px/m";
}

// Part 6 of the Token Test in small: relations taught by moving a token and naming where it is, then orders
// that put tokens where a relation says, touch one with another, and touch plurals slowly and quickly.
TEST_F(SimRobotTest, LearnsRelationsFromPlacementsAndActsOnOrders) {
  const TempDir dir;
  grounding::Store store(dir.path() / "k.db"), relations(dir.path() / "r.db");
  auto predictor = inference::make_predictor("contextual");
  const std::vector<sim::Token> tokens = {
      token("red", sim::TokenSize::large, sim::TokenShape::disc, -0.12, 0.06),
      token("green", sim::TokenSize::large, sim::TokenShape::square, 0.12, 0.06),
      token("white", sim::TokenSize::large, sim::TokenShape::disc, 0.0, -0.10),
      token("yellow", sim::TokenSize::large, sim::TokenShape::square, -0.10, -0.10),
  };
  sim::TabletopScene table;
  table.tokens = tokens;
  table.free_tokens = true;
  sim::SimWorld world(table);
  SimRobot robot(world, store, *predictor);
  robot.set_relation_store(relations);
  double h = 0.6;
  for (const auto& t : tokens) {
    sim::SimWorld view(shown(t, h += 0.1));
    robot.set_world(view);
    ASSERT_TRUE(robot.teach(sim::token_words(t)).ok);
  }
  robot.set_world(world);
  const double rest = table.table_height + sim::Token::kThickness / 2;
  auto put = [&](const sim::Token& t, double x, double y, double z) {
    world.place(t.name, Eigen::Vector3d(x, y, z), Eigen::Vector4d(1, 0, 0, 0));
    world.wait(0.3);
  };
  auto parsed = [](const std::string& text) { return dialogue::parse_command(text); };
  // Nothing moved yet: nothing to learn.
  robot.look();
  dialogue::Command c = parsed("this is next to the green square");
  dialogue::Outcome o = robot.teach_relation(c.relation, c.references);
  EXPECT_FALSE(o.ok);
  EXPECT_NE(o.report.find("nothing move"), std::string::npos) << o.report;
  // "next to": the white disc beside the green square, on two sides; "on": the yellow square on the red disc.
  for (const auto& [dx, dy] : std::vector<std::pair<double, double>>{{-0.085, 0.0}, {0.0, -0.09}}) {
    robot.look();
    put(tokens[2], 0.12 + dx, 0.06 + dy, rest);
    c = parsed("this is next to the green square");
    o = robot.teach_relation(c.relation, c.references);
    ASSERT_TRUE(o.ok) << o.report;
    ASSERT_TRUE(robot.last_relation_teaching());
    EXPECT_EQ(robot.last_relation_teaching()->moved, tokens[2].name);
    put(tokens[2], 0.0, -0.10, rest);
  }
  for (int k = 0; k < 2; ++k) {
    robot.look();
    put(tokens[3], -0.12 + 0.003 * k, 0.06, rest + sim::Token::kThickness);
    c = parsed("this is on the red circle");
    o = robot.teach_relation(c.relation, c.references);
    ASSERT_TRUE(o.ok) << o.report;
    put(tokens[3], -0.10, -0.10, rest);
  }
  EXPECT_EQ(relations.cloud().pushes().size(), 4u);
  // Put on: the white disc comes to rest on the green square.
  o = robot.act(parsed("put the white circle on the green square").order);
  ASSERT_TRUE(o.ok) << o.report;
  world.wait(0.5);
  Eigen::Vector3d white = world.body_position(tokens[2].name), green = world.body_position(tokens[1].name);
  EXPECT_LT((white - green).head<2>().norm(), 0.015) << o.report;
  EXPECT_GT(white.z(), green.z() + 0.002);
  // Put next to: the yellow square beside the red disc, a gap of at most one token width.
  put(tokens[2], 0.0, -0.10, rest);
  o = robot.act(parsed("put the yellow square next to the red circle").order);
  ASSERT_TRUE(o.ok) << o.report;
  world.wait(0.5);
  const double gap = (world.body_position(tokens[3].name) - world.body_position(tokens[0].name)).head<2>().norm() - 0.06;
  EXPECT_GT(gap, 0.0);
  EXPECT_LE(gap, 0.06);
  // A relation never shown is said.
  o = robot.act(parsed("put the yellow square between the red circle and the green square").order);
  EXPECT_FALSE(o.ok);
  EXPECT_NE(o.report.find("'between'"), std::string::npos) << o.report;
  // Touch with: the green square touches the white disc and goes back.
  const Eigen::Vector3d green_was = world.body_position(tokens[1].name);
  world.clear_contact_log();
  o = robot.act(parsed("touch the white circle with the green square").order);
  ASSERT_TRUE(o.ok) << o.report;
  ASSERT_EQ(robot.last_act().steps.size(), 1u);
  ASSERT_TRUE(robot.last_act().steps[0].touch);
  EXPECT_EQ(robot.last_act().steps[0].touch->contact->arm_geom, tokens[1].name);
  EXPECT_EQ(robot.last_act().steps[0].touch->contact->geom, tokens[2].name);
  EXPECT_LT((world.body_position(tokens[1].name) - green_was).head<2>().norm(), 0.01);
  // Plurals at two speeds: every square slowly, then every circle quickly.
  o = robot.act(parsed("touch the squares slowly and the circles quickly").order);
  ASSERT_TRUE(o.ok) << o.report;
  const auto& steps = robot.last_act().steps;
  ASSERT_EQ(steps.size(), 4u) << o.report;
  double slowest_quick = 1e9, fastest_slow = 0;
  for (const auto& st : steps) {
    ASSERT_TRUE(st.touch);
    EXPECT_EQ(st.touch->contact->geom, st.object);
    const bool square = st.object.find("square") != std::string::npos;
    EXPECT_EQ(st.step.manner, square ? language::Manner::slowly : language::Manner::quickly) << st.object;
    (square ? fastest_slow : slowest_quick) =
        square ? std::max(fastest_slow, st.touch->mean_speed_m_s) : std::min(slowest_quick, st.touch->mean_speed_m_s);
  }
  EXPECT_LE(fastest_slow, 0.5 * slowest_quick);
  // A condition perception does not meet: nothing is done.
  o = robot.act(parsed("if there are white squares touch the red circle").order);
  EXPECT_TRUE(o.ok);
  EXPECT_TRUE(robot.last_act().steps.empty());
  EXPECT_EQ(o.report, "There are no white squares, so I do nothing");
  // One that does: the red circle is touched.
  o = robot.act(parsed("if there is a white circle touch the red circle").order);
  ASSERT_TRUE(o.ok) << o.report;
  ASSERT_EQ(robot.last_act().steps.size(), 1u);
  EXPECT_EQ(robot.last_act().steps[0].object, tokens[0].name);
}

TEST_F(SimRobotTest, ReadOnlyKnowledgeAndSchemasAreChecked) {
  const TempDir dir;
  grounding::Store store(dir.path() / "k.db");
  store.set_schema(features::FeatureSchema({{"x", "m", 0, 1, false}}));
  auto predictor = inference::make_predictor("contextual");
  sim::SimWorld world{sim::TabletopScene{}};
  RIS_EXPECT_THROW_MSG(SimRobot(world, store, *predictor), InputError, "holds the features x");
  SimRobotParams bad;
  bad.recognition_features = {"area"};
  RIS_EXPECT_THROW_MSG(bad.validate(), InputError, "'area' is not among");
  bad = {};
  bad.canvas_px_per_m = 5;
  RIS_EXPECT_THROW_MSG(bad.validate(), InputError, "canvas_px_per_m");
  const grounding::SemanticPointCloud knowledge = [&] {
    grounding::SemanticPointCloud c;
    c.set_schema(vision::object_feature_schema(640, 480).select(token_features()));
    return c;
  }();
  SimRobot reader(world, knowledge, *predictor);
  EXPECT_EQ(reader.teach({"red"}).report, "I cannot learn in this session: my knowledge is read-only");
}

TEST_F(SimRobotTest, TeachingASceneNamesWhatTheCameraSeesAfterTheLayout) {
  const TempDir dir;
  sim::SimWorld world(sim::token_test_layout(1));
  const SceneTeaching taught = teach_scene(world, dir / "k.db", {"test", "", ""});
  EXPECT_EQ(taught.taught(), 20u);
  grounding::Store store(dir / "k.db");
  ASSERT_EQ(store.cloud().pushes().size(), 20u);
  EXPECT_EQ(store.cloud().schema(), vision::object_feature_schema(640, 480));  // with the metric area
  for (const auto& o : taught.objects) {
    ASSERT_NE(o.push, 0) << o.name;
    const auto& scene = world.scene();
    const auto it = std::find_if(scene.tokens.begin(), scene.tokens.end(), [&](const sim::Token& t) { return t.name == o.name; });
    ASSERT_NE(it, scene.tokens.end()) << o.name;
    EXPECT_LT((o.position.head<2>() - Eigen::Vector2d(it->x, it->y)).norm(), 0.02) << o.name;
    EXPECT_EQ(o.words.size(), 3u) << o.name;
  }
  EXPECT_EQ(store.cloud().pushes()[0].provenance.source, "test");
  // A scene the camera sees nothing in teaches nothing and creates no store; a store of other features is named.
  sim::SimWorld empty{sim::TabletopScene{}};
  RIS_EXPECT_THROW_MSG(teach_scene(empty, dir / "none.db", {}), InputError, "sees no object");
  EXPECT_FALSE(std::filesystem::exists(dir / "none.db"));
  grounding::Store other(dir / "other.db");
  other.set_schema(features::FeatureSchema({{"x", "m", 0, 1, false}}));
  RIS_EXPECT_THROW_MSG(teach_scene(world, dir / "other.db", {}), InputError, "'x' is not an object feature");
  // A store of the image features alone (taught before the metric area was stored) keeps to them.
  grounding::Store older(dir / "older.db");
  older.set_schema(vision::image_feature_schema(640, 480));
  EXPECT_EQ(teach_scene(world, dir / "older.db", {}).taught(), 20u);
  EXPECT_EQ(grounding::Store(dir / "older.db").cloud().schema(), vision::image_feature_schema(640, 480));
}

TEST_F(SimRobotTest, ARobotForACameraTaughtStoreRecognizesOnWhatStaysTheSameAcrossViews) {
  const SimRobotParams taught = robot_for_store(vision::object_feature_schema(640, 480));
  EXPECT_EQ(taught.features.size(), vision::object_feature_schema(640, 480).size());
  EXPECT_EQ(taught.recognition_features, thesis_token_features());
  // Without the metric area the size is in pixels only: the robot recognizes on all the store holds.
  const SimRobotParams older = robot_for_store(vision::image_feature_schema(640, 480));
  EXPECT_EQ(older.features.size(), std::size_t(vision::kImageFeatureCount));
  EXPECT_TRUE(older.recognition_features.empty());
  EXPECT_EQ(robot_for_store(features::FeatureSchema{}).recognition_features, thesis_token_features());
  RIS_EXPECT_THROW_MSG(robot_for_store(features::FeatureSchema({{"x", "m", 0, 1, false}})), InputError,
                       "'x' is not an object feature");
  // Such a store still has its image's canvas, for ris imagine and ris sim draw.
  EXPECT_EQ(vision::image_canvas(vision::object_feature_schema(640, 480), "test"), std::make_pair(640, 480));
  RIS_EXPECT_THROW_MSG(vision::image_feature_subset(vision::object_feature_schema(640, 480)), InputError,
                       "'metric_area' needs depth");
}

TEST_F(SimRobotTest, DrawingsGoWhereTheTableIsFree) {
  sim::TabletopScene scene;
  Perception seen;
  seen.seg.objects.resize(1);
  seen.seg.objects[0].robot = Eigen::Vector3d(0.0, 0.05, scene.table_height);
  seen.seg.objects[0].metric_area_m2 = 0.0036;
  const sim::DrawingSheet wanted{0.0, 0.05, 0.2, 0.2};
  const auto moved = free_sheet(seen, wanted, scene);
  ASSERT_TRUE(moved);
  EXPECT_GT(std::hypot(moved->centre_x, moved->centre_y - 0.05), 0.1) << "off the object";
  const Perception nothing;
  const auto stays = free_sheet(nothing, wanted, scene);
  ASSERT_TRUE(stays);
  EXPECT_EQ(stays->centre_y, 0.05);
  EXPECT_FALSE(free_sheet(nothing, {0, 0, 2.0, 2.0}, scene)) << "larger than the table";
  const auto projected = [&] {
    grounding::SemanticPointCloud c;
    c.set_schema(vision::object_feature_schema(640, 480).select({"metric_area", "v_mean"}));
    c.push({"dark"}, Eigen::Vector2d(0.001, 20.0));
    return project(c, {"v_mean"});
  }();
  ASSERT_EQ(projected.pushes().size(), 1u);
  EXPECT_EQ(projected.pushes()[0].features[0], 20.0);
  EXPECT_EQ(projected.schema()[0].name, "v_mean");
}

TEST(SimRobotParams, JsonRoundTripsAndNamesBadFields) {
  SimRobotParams p;
  p.features = thesis_token_features();
  p.recognition_features = {"metric_area", "rectangularity"};
  p.segmentation = sim::tabletop_segmentation();
  p.segmentation->min_area_px = 80.0;
  p.metric = inference::Metric::euclidean;
  p.touch.retract = false;
  p.drawing.pen_width_m = 0.003;
  p.drawing.sheet.centre_x = 0.05;
  p.imagination.points = 6;
  p.imagination.optimizer = evolution::Optimizer::cmaes;
  p.canvas_px_per_m = 800.0;
  p.image_dir = "/tmp/imagined";
  const SimRobotParams q = SimRobotParams::from_json(p.to_json());
  EXPECT_EQ(q.to_json(), p.to_json());
  EXPECT_EQ(q.features, p.features);
  EXPECT_EQ(q.recognition_features, p.recognition_features);
  ASSERT_TRUE(q.segmentation);
  EXPECT_EQ(q.segmentation->min_area_px, 80.0);
  EXPECT_FALSE(SimRobotParams::from_json(SimRobotParams{}.to_json()).segmentation);
  EXPECT_EQ(q.metric, inference::Metric::euclidean);
  EXPECT_FALSE(q.touch.retract);
  EXPECT_EQ(q.drawing.sheet.centre_x, 0.05);
  EXPECT_EQ(q.imagination.optimizer, evolution::Optimizer::cmaes);
  EXPECT_EQ(q.image_dir, std::filesystem::path("/tmp/imagined"));
  EXPECT_EQ(p.to_json()["metric"], "euclidean");
  RIS_EXPECT_THROW_MSG(SimRobotParams::from_json({{"metric", "cosine"}}), InputError,
                       "robot.metric: expected euclidean or predictor, got 'cosine'");
  RIS_EXPECT_THROW_MSG(SimRobotParams::from_json({{"canvas_px_per_m", "fine"}}), InputError,
                       "robot.canvas_px_per_m: expected a number, got 'fine'");
  RIS_EXPECT_THROW_MSG(SimRobotParams::from_json({{"imagination", {{"pop", 3}}}}), InputError,
                       "robot.imagination.pop", "unknown field 'pop'");
  RIS_EXPECT_THROW_MSG(SimRobotParams::from_json({{"features", {"loudness"}}}), InputError, "loudness");
}

}  // namespace
}  // namespace ris::robot
