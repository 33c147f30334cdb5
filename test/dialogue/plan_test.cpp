#include "ris/dialogue/plan.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "ris/core/error.h"

namespace ris::dialogue {
namespace {

using language::Manner;
using language::Verb;

// A table of tokens, each with its colour, size and shape; a description's distance to a token is the number of
// its words the token lacks, so the nearest token has the most of them.
class TableResolver : public Resolver {
 public:
  explicit TableResolver(std::vector<std::set<std::string>> tokens) : tokens_(std::move(tokens)) {}
  std::size_t objects() const override { return tokens_.size(); }
  std::vector<double> distances(const std::vector<std::string>& words) override {
    std::vector<double> d;
    for (const auto& w : words)
      if (!kind_.count(w)) throw InputError("I do not know the word '" + w + "'");
    for (const auto& t : tokens_) {
      double missing = 0;
      for (const auto& w : words) missing += t.count(w) ? 0.0 : 1.0;
      d.push_back(missing);
    }
    return d;
  }
  std::vector<std::string> rivals(const std::string& word) override {
    std::vector<std::string> out;
    for (const auto& [w, k] : kind_)
      if (k == kind_.at(word) && w != word) out.push_back(w);
    return out;
  }

 private:
  std::vector<std::set<std::string>> tokens_;
  const std::map<std::string, int> kind_ = {{"red", 0},   {"black", 0}, {"yellow", 0}, {"white", 0},  {"green", 0},
                                            {"blue", 0},  {"large", 1}, {"small", 1},  {"circle", 2}, {"square", 2}};
};

language::Grammar grammar() {
  language::Lexicon l;
  l.words = {"red", "black", "yellow", "white", "green", "blue", "large", "small", "circle", "square"};
  return language::Grammar(l);
}

// The Token Test's part 6 table: the ten large tokens.
TableResolver part_six() {
  return TableResolver({{"red", "large", "circle"},   {"black", "large", "circle"}, {"yellow", "large", "circle"},
                        {"white", "large", "circle"}, {"green", "large", "circle"}, {"red", "large", "square"},
                        {"black", "large", "square"}, {"yellow", "large", "square"}, {"white", "large", "square"},
                        {"green", "large", "square"}});
}

Plan plan_of(const std::string& text, Resolver& r) {
  static const language::Grammar g = grammar();
  const language::ParsedCommand c = language::parse(g, text);
  EXPECT_EQ(c.type, language::CommandType::order) << text << ": " << c.error;
  return plan(c.order, r);
}

std::vector<std::size_t> objects(const Plan& p) {
  std::vector<std::size_t> o;
  for (const auto& s : p.steps) o.push_back(s.object);
  return o;
}

TEST(Plan, PartSixOfTheTokenTest) {
  TableResolver r = part_six();
  Plan p = plan_of("put the red circle on the green square", r);
  ASSERT_TRUE(p.ok) << p.reply;
  ASSERT_EQ(p.steps.size(), 1u);
  EXPECT_EQ(p.steps[0].verb, Verb::put);
  EXPECT_EQ(p.steps[0].object, 0u);
  EXPECT_EQ(p.steps[0].relation.words, "on");
  EXPECT_EQ(p.steps[0].references, std::vector<std::size_t>{9});

  p = plan_of("touch the black circle with the red square", r);
  ASSERT_EQ(p.steps.size(), 1u);
  EXPECT_EQ(p.steps[0].object, 1u);
  EXPECT_EQ(p.steps[0].instrument, std::optional<std::size_t>(5));

  EXPECT_EQ(objects(plan_of("touch the black circle and the red square", r)), (std::vector<std::size_t>{1, 5}));
  EXPECT_EQ(objects(plan_of("touch the black circle or the red square", r)), (std::vector<std::size_t>{1}));

  p = plan_of("if there is a blue circle, touch the red square", r);
  EXPECT_TRUE(p.ok);
  EXPECT_TRUE(p.steps.empty());
  EXPECT_EQ(p.reply, "There is no blue circle, so I do nothing");

  p = plan_of("put the red circle between the yellow square and the green square", r);
  EXPECT_EQ(p.steps[0].references, (std::vector<std::size_t>{7, 9}));

  p = plan_of("touch the squares slowly and the circles quickly", r);
  ASSERT_EQ(p.steps.size(), 10u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(p.steps[k].manner, Manner::slowly);
    EXPECT_GE(p.steps[k].object, 5u);
    EXPECT_EQ(p.steps[5 + k].manner, Manner::quickly);
    EXPECT_LT(p.steps[5 + k].object, 5u);
  }

  EXPECT_EQ(objects(plan_of("touch all the circles, except the green one", r)), (std::vector<std::size_t>{0, 1, 2, 3}));

  p = plan_of("touch the red circle - no - the white square", r);
  EXPECT_EQ(objects(p), std::vector<std::size_t>{8});
  EXPECT_EQ(p.reply, "The white square, not the red circle");

  EXPECT_EQ(objects(plan_of("instead of the white square, touch the yellow circle", r)), std::vector<std::size_t>{2});
  EXPECT_EQ(objects(plan_of("in addition to touching the yellow circle, touch the black circle", r)),
            (std::vector<std::size_t>{2, 1}));
}

TEST(Plan, AConditionThatHoldsActsAndSaysWhatItSaw) {
  TableResolver r = part_six();
  Plan p = plan_of("if there is a black circle, touch the red square", r);
  EXPECT_EQ(objects(p), std::vector<std::size_t>{5});
  EXPECT_EQ(p.reply, "I see a black circle");
  p = plan_of("if there are yellow squares, touch the red square", r);
  EXPECT_EQ(objects(p), std::vector<std::size_t>{5});
  p = plan_of("if there are small squares, touch the red square", r);
  EXPECT_TRUE(p.steps.empty());
  EXPECT_EQ(p.reply, "There are no small squares, so I do nothing");
}

TEST(Plan, InsteadOfLeavesTheObjectOut) {
  TableResolver r = part_six();
  // Without it the white one is the first white token; instead of the white square, the other.
  EXPECT_EQ(objects(plan_of("touch the white one", r)), std::vector<std::size_t>{3});
  EXPECT_EQ(objects(plan_of("instead of the white circle touch the white one", r)), std::vector<std::size_t>{8});
  // Both red tokens left out: the singular is the nearest of the rest, as in items 1 to 23.
  EXPECT_EQ(objects(plan_of("instead of touching the red circle and the red square touch the red one", r)),
            std::vector<std::size_t>{1});
}

TEST(Plan, OneActionNeverUsesAnObjectTwice) {
  TableResolver r = part_six();
  Plan p = plan_of("put the red circle on the red circle", r);
  ASSERT_TRUE(p.ok);
  EXPECT_EQ(p.steps[0].object, 0u);
  EXPECT_NE(p.steps[0].references[0], 0u);
  p = plan_of("touch the circles and the red tokens", r);
  EXPECT_EQ(objects(p), (std::vector<std::size_t>{0, 1, 2, 3, 4, 5}));
}

TEST(Plan, WhatCannotBeResolvedIsSaid) {
  TableResolver r = part_six();
  Plan p = plan_of("touch the small squares", r);
  EXPECT_FALSE(p.ok);
  EXPECT_TRUE(p.steps.empty());
  EXPECT_EQ(p.reply, "I see no small squares");
  TableResolver empty({});
  p = plan_of("touch the red circle", empty);
  EXPECT_FALSE(p.ok);
  EXPECT_EQ(p.reply, "I see nothing");
  // A word the grammar has but the robot was never taught.
  TableResolver r2 = part_six();
  language::Lexicon l;
  l.words = {"purple", "circle"};
  const language::Grammar g(l);
  p = plan(language::parse(g, "touch the purple circle").order, r2);
  EXPECT_FALSE(p.ok);
  EXPECT_NE(p.reply.find("'purple'"), std::string::npos) << p.reply;
}

}  // namespace
}  // namespace ris::dialogue
