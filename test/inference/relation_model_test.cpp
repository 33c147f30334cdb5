#include "ris/inference/relation_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::inference {
namespace {

using features::Placement;

constexpr double kTable = 0.0, kTop = 0.004, kWidth = 0.06;

Placement token(double x, double y, double z = kTop) { return {Eigen::Vector3d(x, y, z), kWidth}; }

// A person's demonstrations: each relation shown `n` times around references at random places, as the scoring
// rules of the Token Test describe it.
grounding::SemanticPointCloud demonstrations(int n, std::uint64_t seed) {
  grounding::SemanticPointCloud cloud(features::relation_schema());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), angle(0.0, 2 * M_PI);
  for (int k = 0; k < n; ++k) {
    const Placement r = token(0.3 + 0.1 * u(rng), 0.1 * u(rng)), r2 = token(r.centre.x() + 0.2, r.centre.y() + 0.05 * u(rng));
    // The token starts anywhere 2.5 to 5 widths to the reference's left.
    const Placement before = token(r.centre.x() - 0.15 - 0.075 * (1 + u(rng)), r.centre.y() + 0.15 * u(rng));
    // on: centred on it within 5 mm, one token higher.
    cloud.push({"on"}, features::relation_features(before, token(r.centre.x() + 0.005 * u(rng), r.centre.y() + 0.005 * u(rng), 2 * kTop), {r}));
    // next to: a gap of 0.2 to 0.6 widths, on any side.
    const double a = angle(rng), d = kWidth * (1.0 + 0.4 + 0.2 * u(rng));
    cloud.push({"next_to"}, features::relation_features(before, token(r.centre.x() + d * std::cos(a), r.centre.y() + d * std::sin(a)), {r}));
    // away from: 3 to 4 widths farther, straight out.
    const Eigen::Vector2d out = (before.centre - r.centre).head<2>().normalized();
    const Eigen::Vector2d far = before.centre.head<2>() + out * kWidth * (3.5 + 0.5 * u(rng));
    cloud.push({"away_from"}, features::relation_features(before, token(far.x(), far.y()), {r}));
    // between: near the middle, a little off the line.
    const Eigen::Vector2d mid = (r.centre + r2.centre).head<2>() / 2 + Eigen::Vector2d(0.01 * u(rng), 0.01 * u(rng));
    cloud.push({"between"}, features::relation_features(before, token(mid.x(), mid.y()), {r, r2}));
  }
  return cloud;
}

RelationModel model(const grounding::SemanticPointCloud& c, const std::string& w) { return learn_relation(c, w); }

TableSpace table() {
  TableSpace t;
  t.table_z = kTable;
  t.min = {0.05, -0.35};
  t.max = {0.65, 0.35};
  return t;
}

// The Token Test's scoring rules, on the goal.
bool on(const Eigen::Vector3d& g, const Placement& r) { return (g - r.centre).head<2>().norm() < 0.25 * kWidth && g.z() > r.centre.z(); }
bool next_to(const Eigen::Vector3d& g, const Placement& r) {
  const double gap = (g - r.centre).head<2>().norm() - kWidth;  // edge to edge, for two tokens of one width
  return gap > 0.0 && gap <= kWidth;
}

TEST(RelationModel, LearntFromFiveDemonstrationsMeetsTheScoringRules) {
  const auto cloud = demonstrations(5, 3);
  const Placement moved = token(0.25, -0.15), red = token(0.40, 0.05), green = token(0.45, -0.10);
  TableSpace t = table();
  t.others = {token(0.2, 0.2)};

  const RelationModel on_model = model(cloud, "on"), away = model(cloud, "away from"), between = model(cloud, "between");
  auto g = relation_goal("on", moved, {red}, t, &on_model);
  ASSERT_TRUE(g);
  EXPECT_TRUE(on(g->centre, red)) << g->centre.transpose();

  // The spread of the sides makes offset_x, offset_y weigh little: the goal is on the side the object is.
  const RelationModel next = model(cloud, "next to");
  g = relation_goal("next to", moved, {red}, t, &next);
  ASSERT_TRUE(g);
  EXPECT_TRUE(next_to(g->centre, red)) << g->centre.transpose();
  EXPECT_LT((g->centre - moved.centre).norm(), (red.centre - moved.centre).norm());
  EXPECT_GT(next.spread[0], 0.5);
  EXPECT_LT(next.spread[2], 0.3);

  g = relation_goal("away from", moved, {red}, t, &away);
  ASSERT_TRUE(g);
  const double before = (moved.centre - red.centre).head<2>().norm(), after = (g->centre - red.centre).head<2>().norm();
  EXPECT_GE(after - before, 2 * kWidth) << g->centre.transpose();

  g = relation_goal("between", moved, {red, green}, t, &between);
  ASSERT_TRUE(g);
  const Eigen::Vector2d a = red.centre.head<2>(), ab = green.centre.head<2>() - a, p = g->centre.head<2>();
  const double along = (p - a).dot(ab) / ab.squaredNorm();
  const double across = std::abs(ab.x() * (p - a).y() - ab.y() * (p - a).x()) / ab.norm();
  EXPECT_GT(along, 0.0);
  EXPECT_LT(along, 1.0);
  EXPECT_LE(across, kWidth);
}

TEST(RelationModel, TheFixedDefinitionsAreTheBaseline) {
  const Placement moved = token(0.25, -0.15), red = token(0.40, 0.05);
  RelationParams fixed;
  fixed.method = RelationMethod::fixed;
  const TableSpace t = table();
  auto g = relation_goal("on", moved, {red}, t, nullptr, fixed);
  ASSERT_TRUE(g);
  EXPECT_TRUE(on(g->centre, red));
  g = relation_goal("next to", moved, {red}, t, nullptr, fixed);
  ASSERT_TRUE(g);
  EXPECT_TRUE(next_to(g->centre, red)) << g->centre.transpose();
  RIS_EXPECT_THROW_MSG(relation_goal("under", moved, {red}, t, nullptr, fixed), InputError, "'under'");
}

TEST(RelationModel, AGoalKeepsClearOfOtherObjects) {
  const auto cloud = demonstrations(5, 4);
  const Placement moved = token(0.25, -0.15), red = token(0.40, 0.05);
  TableSpace t = table();
  // The place straight between the object and the reference is taken.
  const Eigen::Vector2d toward = red.centre.head<2>() + (moved.centre - red.centre).head<2>().normalized() * 1.4 * kWidth;
  t.others = {token(toward.x(), toward.y())};
  const RelationModel next = model(cloud, "next to");
  const auto g = relation_goal("next to", moved, {red}, t, &next);
  ASSERT_TRUE(g);
  for (const auto& o : t.others) EXPECT_GT((g->centre - o.centre).head<2>().norm(), kWidth);
  EXPECT_TRUE(next_to(g->centre, red));
  // A table with no room: none.
  t.min = t.max = {0.0, 0.0};
  EXPECT_FALSE(relation_goal("next to", moved, {red}, t, &next));
}

// Demonstrations that all start a similar way agree on how much nearer the object came as much as on where it
// went: of distance and approach, the model keeps the one they agree on more, and a token far away is still put
// on the reference, not at the demonstrated approach.
TEST(RelationModel, OfDistanceAndApproachTheOneTheDemonstrationsAgreeOnIsKept) {
  // Twenty sets of five demonstrations: "on" and "next to" always keep the distance; "away from" keeps the
  // approach but when its five starts happen to say little (the slope is a noisy estimate from five points).
  int away_right = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto cloud = demonstrations(5, seed);
    const RelationModel on_model = model(cloud, "on"), away = model(cloud, "away from"), next = model(cloud, "next to");
    EXPECT_TRUE(std::isinf(on_model.spread[3])) << "on, seed " << seed << ": where it started says nothing";
    EXPECT_TRUE(std::isfinite(on_model.spread[2]));
    EXPECT_TRUE(std::isinf(next.spread[3])) << "next to, seed " << seed;
    EXPECT_TRUE(std::isinf(away.spread[2]) != std::isinf(away.spread[3])) << "one of the two is left out";
    away_right += std::isinf(away.spread[2]);  // where it ends follows where it started
  }
  EXPECT_GE(away_right, 18);
  // Every demonstration from 2.5 widths away; the token asked to move is 7 widths away.
  grounding::SemanticPointCloud same(features::relation_schema());
  for (int k = 0; k < 5; ++k) {
    const Placement r = token(0.3, 0.01 * k), before = token(0.3 - 0.15, 0.01 * k);
    same.push({"on"}, features::relation_features(before, token(0.3 + 0.001 * k, 0.01 * k, 2 * kTop), {r}));
  }
  const RelationModel m = model(same, "on");
  const Placement red = token(0.5, 0.0), moved = token(0.08, 0.0);
  const auto g = relation_goal("on", moved, {red}, table(), &m);
  ASSERT_TRUE(g);
  EXPECT_TRUE(on(g->centre, red)) << g->centre.transpose();
}

TEST(RelationModel, WhatWasNeverShownIsSaid) {
  const auto cloud = demonstrations(1, 5);
  EXPECT_THROW(learn_relation(cloud, "under"), UnknownWordError);
  EXPECT_EQ(relation_key("next  to "), "next_to");
  EXPECT_EQ(learn_relation(cloud, "next to").demonstrations, 1u);
  RIS_EXPECT_THROW_MSG(learn_relation(grounding::SemanticPointCloud(features::FeatureSchema::identity(7)), "on"), InputError,
                       "relation features");
  // One demonstration: the floors stand for the spread.
  const RelationModel m = learn_relation(cloud, "on");
  EXPECT_EQ(m.demonstrations, 1u);
  EXPECT_DOUBLE_EQ(m.spread[4], RelationParams{}.spread_floor[4]);
  RelationParams bad;
  bad.spread_floor.pop_back();
  RIS_EXPECT_THROW_MSG(bad.validate(), InputError, "spread_floor");
}

}  // namespace
}  // namespace ris::inference
