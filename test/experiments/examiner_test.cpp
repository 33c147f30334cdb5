#include "ris/experiments/examiner.h"

#include <gtest/gtest.h>

namespace ris::experiments {
namespace {

sim::Token token(const std::string& colour, sim::TokenShape shape, double x, double y) {
  sim::Token t;
  t.color = colour;
  t.shape = shape;
  t.name = sim::default_token_name(t);
  t.x = x;
  t.y = y;
  return t;
}

const std::vector<sim::Token>& layout() {
  static const std::vector<sim::Token> t = {
      token("red", sim::TokenShape::disc, 0.0, 0.0),     token("black", sim::TokenShape::disc, 0.1, 0.0),
      token("green", sim::TokenShape::disc, 0.2, 0.0),   token("red", sim::TokenShape::square, 0.0, 0.1),
      token("green", sim::TokenShape::square, 0.1, 0.1), token("yellow", sim::TokenShape::square, 0.2, 0.1)};
  return t;
}

language::Order order(const std::string& text) {
  language::Lexicon l;
  l.words = {"red", "black", "yellow", "white", "green", "blue", "large", "small", "circle", "square"};
  static const language::Grammar g(l);
  const auto c = language::parse(g, text);
  EXPECT_EQ(c.type, language::CommandType::order) << text << ": " << c.error;
  return c.order;
}

// A table where nothing moved, and the finger touched `touched` in order at `speeds`.
OrderOutcome touched(const std::vector<std::string>& names, const std::vector<double>& speeds = {}) {
  OrderOutcome o;
  for (const auto& t : layout()) o.before[t.name] = o.after[t.name] = Eigen::Vector3d(t.x, t.y, 0.002);
  for (std::size_t k = 0; k < names.size(); ++k) {
    sim::Contact c;
    c.arm_geom = "finger";
    c.geom = names[k];
    c.tip_speed_m_s = k < speeds.size() ? speeds[k] : 0.03;
    o.contacts.push_back(c);
    sim::Contact table = c;
    table.geom = "table_top";  // what is not a token is never scored
    o.contacts.push_back(table);
  }
  return o;
}

TEST(Examiner, TouchesAndTheirOrder) {
  const auto& t = layout();
  const auto both = order("touch the black circle and the red square");
  EXPECT_TRUE(examine(both, t, touched({"black_large_disc", "red_large_square"})).right);
  EXPECT_FALSE(examine(both, t, touched({"red_large_square", "black_large_disc"})).right) << "in the order said";
  EXPECT_FALSE(examine(both, t, touched({"black_large_disc"})).right);
  const OrderScore extra = examine(both, t, touched({"black_large_disc", "red_large_square", "green_large_disc"}));
  EXPECT_FALSE(extra.right);
  EXPECT_NE(extra.why.find("green_large_disc"), std::string::npos) << extra.why;
  const auto either = order("touch the black circle or the red square");
  EXPECT_TRUE(examine(either, t, touched({"red_large_square"})).right);
  EXPECT_FALSE(examine(either, t, touched({"black_large_disc", "red_large_square"})).right);
  EXPECT_FALSE(examine(either, t, touched({})).right);
  const auto circles = order("touch all the circles except the green one");
  EXPECT_TRUE(examine(circles, t, touched({"black_large_disc", "red_large_disc"})).right);
  EXPECT_FALSE(examine(circles, t, touched({"black_large_disc", "red_large_disc", "green_large_disc"})).right);
  EXPECT_FALSE(examine(circles, t, touched({"black_large_disc"})).right);
}

TEST(Examiner, MannersConditionsInsteadAndCorrections) {
  const auto& t = layout();
  const auto manners = order("touch the squares slowly and the circles quickly");
  const std::vector<std::string> all = {"red_large_square", "green_large_square", "yellow_large_square",
                                        "red_large_disc",   "black_large_disc",   "green_large_disc"};
  EXPECT_TRUE(examine(manners, t, touched(all, {0.012, 0.012, 0.012, 0.06, 0.06, 0.06})).right);
  const OrderScore same = examine(manners, t, touched(all, {0.03, 0.03, 0.03, 0.04, 0.04, 0.04}));
  EXPECT_FALSE(same.right);
  EXPECT_NE(same.why.find("half"), std::string::npos) << same.why;
  const auto blue = order("if there is a blue circle touch the red square");
  EXPECT_TRUE(examine(blue, t, touched({})).right);
  EXPECT_FALSE(examine(blue, t, touched({"red_large_square"})).right);
  const auto black = order("if there is a black circle touch the red square");
  EXPECT_TRUE(examine(black, t, touched({"red_large_square"})).right);
  EXPECT_FALSE(examine(black, t, touched({})).right);
  const auto instead = order("instead of the green square touch the yellow square");
  EXPECT_TRUE(examine(instead, t, touched({"yellow_large_square"})).right);
  EXPECT_FALSE(examine(instead, t, touched({"green_large_square", "yellow_large_square"})).right);
  const auto corrected = order("touch the red circle no the green square");
  EXPECT_TRUE(examine(corrected, t, touched({"green_large_square"})).right);
  EXPECT_FALSE(examine(corrected, t, touched({"red_large_disc"})).right);
}

TEST(Examiner, PlacementsByTheRules) {
  const auto& t = layout();
  auto put = [&](const std::string& name, const Eigen::Vector3d& at) {
    OrderOutcome o = touched({name});
    o.after[name] = at;
    return o;
  };
  const auto on = order("put the red circle on the green square");
  EXPECT_TRUE(examine(on, t, put("red_large_disc", Eigen::Vector3d(0.105, 0.1, 0.006))).right);
  EXPECT_FALSE(examine(on, t, put("red_large_disc", Eigen::Vector3d(0.14, 0.1, 0.002))).right);
  const auto next = order("put the red circle next to the yellow square");
  EXPECT_TRUE(examine(next, t, put("red_large_disc", Eigen::Vector3d(0.2, 0.2, 0.002))).right);
  EXPECT_FALSE(examine(next, t, put("red_large_disc", Eigen::Vector3d(0.2, 0.25, 0.002))).right);
  const auto away = order("put the red circle away from the green square");
  EXPECT_TRUE(examine(away, t, put("red_large_disc", Eigen::Vector3d(-0.12, -0.08, 0.002))).right);
  EXPECT_FALSE(examine(away, t, put("red_large_disc", Eigen::Vector3d(-0.02, -0.02, 0.002))).right);
  const auto between = order("put the red square between the red circle and the green circle");
  EXPECT_TRUE(examine(between, t, put("red_large_square", Eigen::Vector3d(0.15, 0.04, 0.002))).right);
  // Beside a segment other tokens stand on: its edge within one width of it.
  EXPECT_TRUE(examine(between, t, put("red_large_square", Eigen::Vector3d(0.1, -0.085, 0.002))).right);
  EXPECT_FALSE(examine(between, t, put("red_large_square", Eigen::Vector3d(0.1, -0.1, 0.002))).right);
  EXPECT_FALSE(examine(between, t, put("red_large_square", Eigen::Vector3d(0.25, 0.0, 0.002))).right);
  // Another token moved too: wrong.
  OrderOutcome bumped = put("red_large_disc", Eigen::Vector3d(0.105, 0.1, 0.006));
  bumped.after["yellow_large_square"].x() += 0.03;
  EXPECT_FALSE(examine(on, t, bumped).right);
}

TEST(Examiner, TouchWith) {
  const auto& t = layout();
  const auto with = order("touch the black circle with the red square");
  OrderOutcome o = touched({"red_large_square"});
  sim::Contact held;
  held.arm_geom = "red_large_square";
  held.geom = "black_large_disc";
  o.contacts.push_back(held);
  EXPECT_TRUE(examine(with, t, o).right);
  EXPECT_FALSE(examine(with, t, touched({"red_large_square", "black_large_disc"})).right) << "the finger, not the square";
}

}  // namespace
}  // namespace ris::experiments
