// libFuzzer target: the parser of typed and heard commands (dialogue::parse_command, on the command language's
// templates: "this is a|the ...", "touch ...", "imagine ...", "yes", "no", the relations taught ("this is next to
// the ..."), and the orders of part 6), and the State Machine that acts on them (dialogue::StateMachine::hear, what
// ris shell and ris listen feed every line or recognized utterance).
//
// Input: text; each line is one utterance.
//
// parse_command never throws (state_machine.h), so here any exception is a finding, InputError too.
// Invariants: its text is the utterance's words (core/text.h lowercase_words with "'" and digits) joined by
// single spaces; kind and contents agree (unknown, yes and no have none; teach and imagine one description; touch
// one or more; none empty, none holding an article or "token"/"one", every word one of the utterance's; an order
// has actions, a relation as many references as it takes); parsing its own text gives the same command. The
// State Machine, with and without confirmation, does exactly what its header says, turn by turn, against a model
// of it.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_common.h"
#include "ris/core/text.h"
#include "ris/dialogue/state_machine.h"

// Parsing is linear in the text; 64 KiB is hundreds of lines.
constexpr std::size_t kMaxInput = 64 * 1024;

namespace {

using ris::dialogue::Command;
using ris::dialogue::CommandKind;
using ris::dialogue::State;
using Words = std::vector<std::string>;

class RecordingRobot : public ris::dialogue::Robot {
 public:
  std::vector<std::pair<CommandKind, std::vector<Words>>> calls;
  ris::dialogue::Outcome teach(const Words& w) override { return record(CommandKind::teach, {w}); }
  ris::dialogue::Outcome touch(const std::vector<Words>& d) override { return record(CommandKind::touch, d); }
  ris::dialogue::Outcome imagine(const Words& w) override { return record(CommandKind::imagine, {w}); }
  ris::dialogue::Outcome act(const ris::language::Order&) override { return record(CommandKind::order, {}); }
  ris::dialogue::Outcome teach_relation(const ris::language::RelationWord&,
                                        const std::vector<ris::language::NounPhrase>&) override {
    return record(CommandKind::teach_relation, {});
  }

 private:
  ris::dialogue::Outcome record(CommandKind k, std::vector<Words> d) {
    calls.emplace_back(k, std::move(d));
    return {true, "done " + std::to_string(calls.size())};
  }
};

bool acts(CommandKind k) {
  return k == CommandKind::teach || k == CommandKind::touch || k == CommandKind::imagine || k == CommandKind::order ||
         k == CommandKind::teach_relation;
}

Command parse(const std::string& text) {
  Command c;
  ris::fuzz::must("parse_command", [&] { c = ris::dialogue::parse_command(text); });
  return c;
}

void check_command(const std::string& text, const Command& c) {
  const Words words = ris::lowercase_words(text, "'", true);
  RIS_FUZZ_CHECK(c.text == ris::join_words(words), "the command's text is not the utterance's words");
  const std::string kind = ris::dialogue::to_string(c.kind);
  switch (c.kind) {
    case CommandKind::unknown: RIS_FUZZ_CHECK(c.descriptions.empty(), "an unknown command with descriptions"); break;
    case CommandKind::yes:
    case CommandKind::no:
      RIS_FUZZ_CHECK(c.descriptions.empty() && c.text == kind, "a yes/no that is not the one word");
      break;
    case CommandKind::teach:
    case CommandKind::imagine:
      RIS_FUZZ_CHECK(c.descriptions.size() == 1, kind + " with " + std::to_string(c.descriptions.size()) + " descriptions");
      RIS_FUZZ_CHECK(c.text.starts_with(c.kind == CommandKind::teach ? "this is " : "imagine "), kind + ": the text");
      break;
    case CommandKind::touch:
      RIS_FUZZ_CHECK(!c.descriptions.empty(), "touch: no description");
      RIS_FUZZ_CHECK(c.text.starts_with("touch "), "touch: the text");
      break;
    case CommandKind::order:
      RIS_FUZZ_CHECK(c.descriptions.empty() && !c.order.actions.empty(), "an order without actions");
      break;
    case CommandKind::teach_relation:
      RIS_FUZZ_CHECK(c.descriptions.empty() && int(c.references.size()) == c.relation.references,
                     "a relation taught with " + std::to_string(c.references.size()) + " references");
      RIS_FUZZ_CHECK(c.text.starts_with("this is "), "teach relation: the text");
      break;
  }
  for (const Words& d : c.descriptions) {
    RIS_FUZZ_CHECK(!d.empty(), kind + ": an empty description");
    for (const std::string& w : d) {
      RIS_FUZZ_CHECK(w != "a" && w != "an" && w != "the" && w != "token" && w != "one",
                     kind + ": the description keeps '" + w + "'");
      RIS_FUZZ_CHECK(std::find(words.begin(), words.end(), w) != words.end(), kind + ": '" + w + "' was not said");
    }
  }
  const Command again = parse(c.text);
  RIS_FUZZ_CHECK(again.kind == c.kind && again.descriptions == c.descriptions && again.text == c.text &&
                     again.order == c.order && again.references == c.references && again.relation == c.relation,
                 "parsing the command's own text gives another command");
}

// Runs the State Machine over `lines` and checks every turn against what the header promises.
void check_machine(const std::vector<std::string>& lines, bool confirm) {
  RecordingRobot robot;
  ris::dialogue::StateMachine machine(robot, ris::dialogue::StateMachineParams{confirm});
  bool confirming = false;
  Command pending;
  std::size_t calls = 0;
  for (const std::string& line : lines) {
    const Command c = parse(line);
    ris::dialogue::Turn t;
    ris::fuzz::must("StateMachine::hear", [&] { t = machine.hear(line); });
    RIS_FUZZ_CHECK(t.heard.kind == c.kind && t.heard.text == c.text, "the turn did not hear what parse_command parses");
    const CommandKind act = confirming ? (c.kind == CommandKind::yes ? pending.kind : CommandKind::unknown)
                                       : (confirm ? CommandKind::unknown : c.kind);
    const bool will_confirm = !confirming && confirm && acts(c.kind);
    if (acts(act)) {
      const Command& done = confirming ? pending : c;
      RIS_FUZZ_CHECK(t.acted, "the robot did not act on a " + ris::dialogue::to_string(act));
      RIS_FUZZ_CHECK(robot.calls.size() == calls + 1, "the robot was not asked once");
      RIS_FUZZ_CHECK(robot.calls.back().first == done.kind && robot.calls.back().second == done.descriptions,
                     "the robot was asked for something else than the command");
      RIS_FUZZ_CHECK(t.reply == t.outcome.report, "the reply is not the outcome's report");
      ++calls;
    } else {
      RIS_FUZZ_CHECK(!t.acted && robot.calls.size() == calls, "the robot acted on a turn that does not act");
    }
    if (will_confirm) {
      RIS_FUZZ_CHECK(t.reply == "Did you say: " + c.text + "?", "the confirmation question");
      pending = c;
    }
    confirming = will_confirm;
    const State expected = confirming ? State::confirming : State::initial;
    RIS_FUZZ_CHECK(t.state == expected && machine.state() == expected, "the state after '" + c.text + "'");
    RIS_FUZZ_CHECK(!t.reply.empty(), "a turn without a reply");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxInput) return -1;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> lines;
  for (std::size_t at = 0; at <= text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    lines.emplace_back(text.substr(at, end - at));
    at = end + 1;
  }
  for (const std::string& line : lines) check_command(line, parse(line));
  check_command(std::string(text), parse(std::string(text)));  // the whole text as one utterance
  check_machine(lines, false);
  check_machine(lines, true);
  return 0;
}
