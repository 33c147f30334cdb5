#include "ris/dialogue/state_machine.h"

#include <gtest/gtest.h>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::dialogue {
namespace {

using Words = std::vector<std::string>;

TEST(Command, ParsesTheTemplatesAndDropsArticlesAndGenericNouns) {
  Command c = parse_command("Touch the red circle and the green square.");
  EXPECT_EQ(c.kind, CommandKind::touch);
  EXPECT_EQ(c.descriptions, (std::vector<Words>{{"red", "circle"}, {"green", "square"}}));
  EXPECT_EQ(c.text, "touch the red circle and the green square");
  EXPECT_EQ(parse_command("touch a red one").descriptions, (std::vector<Words>{{"red"}}));
  EXPECT_EQ(parse_command("touch a yellow token").descriptions, (std::vector<Words>{{"yellow"}}));
  c = parse_command("this is a small black circle");
  EXPECT_EQ(c.kind, CommandKind::teach);
  EXPECT_EQ(c.descriptions, (std::vector<Words>{{"small", "black", "circle"}}));
  EXPECT_EQ(parse_command("imagine a blue square").kind, CommandKind::imagine);
  // Words of any script stay whole.
  c = parse_command("this is a c\xc3\xadrculo peque\xc3\xb1o verde");
  EXPECT_EQ(c.kind, CommandKind::teach);
  EXPECT_EQ(c.descriptions, (std::vector<Words>{{"c\xc3\xadrculo", "peque\xc3\xb1o", "verde"}}));
  EXPECT_EQ(parse_command("yes").kind, CommandKind::yes);
  EXPECT_EQ(parse_command("NO").kind, CommandKind::no);
  for (const char* bad : {"", "touch", "touch red circle", "touch the", "touch a token", "this is", "this is red",
                          "put the red circle", "touch the red circle and", "imagine", "yes no", "dance for me"})
    EXPECT_EQ(parse_command(bad).kind, CommandKind::unknown) << "'" << bad << "'";
}

// The command language's other orders go to the robot as trees; the thesis' touches stay touches.
TEST(Command, OrdersBeyondTheThesisAreTreesAndRelationsAreTaught) {
  Command c = parse_command("put the red circle on the green square");
  EXPECT_EQ(c.kind, CommandKind::order);
  ASSERT_EQ(c.order.actions.size(), 1u);
  EXPECT_EQ(c.order.actions[0].verb, language::Verb::put);
  EXPECT_EQ(c.order.actions[0].relation.words, "on");
  // Words never heard are property words in typed text.
  c = parse_command("touch the blickets slowly");
  EXPECT_EQ(c.kind, CommandKind::order);
  EXPECT_EQ(c.order.actions[0].targets[0].object.words, Words{"blicket"});
  EXPECT_EQ(parse_command("touch the red circle or the green square").kind, CommandKind::order);
  EXPECT_EQ(parse_command("touch the red circle - no - the white square").kind, CommandKind::order);
  EXPECT_EQ(parse_command("touch the red circle and the white square").kind, CommandKind::touch);
  c = parse_command("this is between the red square and the green circle");
  EXPECT_EQ(c.kind, CommandKind::teach_relation);
  EXPECT_EQ(c.relation.words, "between");
  ASSERT_EQ(c.references.size(), 2u);
  EXPECT_EQ(c.references[1].words, (Words{"green", "circle"}));
  // With no relations, "on" is a word like any other, and the command no order.
  EXPECT_EQ(parse_command("put the red circle on the green square", {{"between", 2}}).kind, CommandKind::unknown);
}

// A test double that records what the State Machine asked for.
class RecordingRobot : public Robot {
 public:
  std::vector<std::string> calls;
  Outcome teach(const Words& w) override { return record("teach", {w}); }
  Outcome touch(const std::vector<Words>& d) override { return record("touch", d); }
  Outcome imagine(const Words& w) override { return record("imagine", {w}); }

 private:
  Outcome record(const std::string& what, const std::vector<Words>& d) {
    std::string s = what;
    for (const auto& words : d) {
      s += " |";
      for (const auto& x : words) s += " " + x;
    }
    calls.push_back(s);
    return {true, "done: " + s};
  }
};

TEST(StateMachine, ConfirmsBeforeActingAndReturnsToTheInitialStateOnAnythingElse) {
  RecordingRobot robot;
  StateMachine sm(robot);
  Turn t = sm.hear("touch the red circle");
  EXPECT_EQ(t.state, State::confirming);
  EXPECT_EQ(t.reply, "Did you say: touch the red circle?");
  EXPECT_FALSE(t.acted);
  EXPECT_TRUE(robot.calls.empty());
  t = sm.hear("yes");
  EXPECT_TRUE(t.acted);
  EXPECT_EQ(t.state, State::initial);
  EXPECT_EQ(robot.calls, (std::vector<std::string>{"touch | red circle"}));
  // "no" cancels.
  sm.hear("this is a green square");
  t = sm.hear("no");
  EXPECT_FALSE(t.acted);
  EXPECT_EQ(t.state, State::initial);
  EXPECT_EQ(robot.calls.size(), 1u);
  // Anything else while confirming: back to the initial state, nothing done.
  sm.hear("imagine a small black circle");
  t = sm.hear("touch the white square");
  EXPECT_EQ(t.state, State::initial);
  EXPECT_NE(t.reply.find("expected yes or no"), std::string::npos);
  EXPECT_EQ(robot.calls.size(), 1u);
  // Not understood in the initial state: a reply naming it, and the state stays.
  t = sm.hear("dance for me");
  EXPECT_EQ(t.state, State::initial);
  EXPECT_EQ(t.reply, "I did not understand 'dance for me'.");
  t = sm.hear("yes");
  EXPECT_FALSE(t.acted) << "a yes with nothing to confirm does nothing";
  // Bad audio: back to the initial state from anywhere.
  sm.hear("touch the red circle");
  ASSERT_EQ(sm.state(), State::confirming);
  t = sm.rejected("silence");
  EXPECT_EQ(t.state, State::initial);
  EXPECT_NE(t.reply.find("silence"), std::string::npos);
  EXPECT_EQ(sm.hear("yes").acted, false);
}

TEST(StateMachine, WithoutConfirmationEveryCommandActsAtOnce) {
  RecordingRobot robot;
  StateMachine sm(robot, {.confirm = false});
  EXPECT_TRUE(sm.hear("this is a small red circle").acted);
  EXPECT_TRUE(sm.hear("touch the red circle and the green square").acted);
  EXPECT_TRUE(sm.hear("imagine a small black circle").acted);
  EXPECT_EQ(robot.calls, (std::vector<std::string>{"teach | small red circle", "touch | red circle | green square",
                                                   "imagine | small black circle"}));
  EXPECT_EQ(sm.state(), State::initial);
}

TEST(StateMachineParams, JsonRoundTripsAndTheReadParamsActAlike) {
  const StateMachineParams p{.confirm = false};
  const StateMachineParams q = StateMachineParams::from_json(p.to_json());
  EXPECT_EQ(q.to_json(), p.to_json());
  EXPECT_FALSE(q.confirm);
  RecordingRobot robot;
  StateMachine sm(robot, q);
  EXPECT_TRUE(sm.hear("touch the red circle").acted);  // no confirmation asked
  EXPECT_TRUE(StateMachineParams::from_json(nlohmann::json::object()).confirm);
  RIS_EXPECT_THROW_MSG(StateMachineParams::from_json({{"confirm", "no"}}), InputError, "state_machine.confirm",
                       "true or false", "'no'");
  RIS_EXPECT_THROW_MSG(StateMachineParams::from_json({{"confirmation", false}}), InputError,
                       "state_machine.confirmation", "unknown field 'confirmation'");
}

}  // namespace
}  // namespace ris::dialogue
