#include "ris/dialogue/state_machine.h"

#include <algorithm>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "ris/core/text.h"

namespace ris::dialogue {

std::string to_string(CommandKind k) {
  switch (k) {
    case CommandKind::teach: return "teach";
    case CommandKind::touch: return "touch";
    case CommandKind::imagine: return "imagine";
    case CommandKind::yes: return "yes";
    case CommandKind::no: return "no";
    case CommandKind::unknown: return "unknown";
  }
  return "?";
}

std::string to_string(State s) { return s == State::initial ? "initial" : "confirming"; }

namespace {
bool article(const std::string& w) { return w == "a" || w == "an" || w == "the"; }
bool generic(const std::string& w) { return w == "token" || w == "one"; }

// "a|the w1 w2 ..." → the descriptive words; empty when malformed.
std::vector<std::string> description(const std::vector<std::string>& w, std::size_t from, std::size_t to) {
  if (from >= to || !article(w[from])) return {};
  std::vector<std::string> d;
  for (std::size_t i = from + 1; i < to; ++i) {
    if (article(w[i])) return {};
    if (!generic(w[i])) d.push_back(w[i]);
  }
  // "a token" alone names no property: anything is right, which no predictor can ask; keep it unknown.
  return d;
}
}  // namespace

Command parse_command(const std::string& text) {
  Command c;
  const std::vector<std::string> w = lowercase_words(text, "'-", true);
  c.text = join_words(w);
  if (w.size() == 1 && (w[0] == "yes" || w[0] == "no")) {
    c.kind = w[0] == "yes" ? CommandKind::yes : CommandKind::no;
    return c;
  }
  if (w.size() >= 4 && w[0] == "this" && w[1] == "is") {
    auto d = description(w, 2, w.size());
    if (!d.empty()) c.kind = CommandKind::teach, c.descriptions = {d};
  } else if (w.size() >= 3 && w[0] == "touch") {
    const auto and_at = std::find(w.begin(), w.end(), "and");
    const std::size_t split_at = std::size_t(and_at - w.begin());
    auto first = description(w, 1, split_at);
    if (!first.empty()) {
      c.descriptions = {first};
      if (and_at != w.end()) {
        auto second = description(w, split_at + 1, w.size());
        if (second.empty()) c.descriptions.clear();
        else c.descriptions.push_back(second);
      }
      if (!c.descriptions.empty()) c.kind = CommandKind::touch;
    }
  } else if (w.size() >= 3 && w[0] == "imagine") {
    auto d = description(w, 1, w.size());
    if (!d.empty()) c.kind = CommandKind::imagine, c.descriptions = {d};
  }
  if (c.kind == CommandKind::unknown) c.descriptions.clear();
  return c;
}

StateMachine::StateMachine(Robot& robot, StateMachineParams params) : robot_(robot), params_(params) {}

Turn StateMachine::act(const Command& c, Turn t) {
  t.acted = true;
  switch (c.kind) {
    case CommandKind::teach: t.outcome = robot_.teach(c.descriptions[0]); break;
    case CommandKind::touch: t.outcome = robot_.touch(c.descriptions); break;
    case CommandKind::imagine: t.outcome = robot_.imagine(c.descriptions[0]); break;
    default: t.acted = false; break;
  }
  t.reply = t.outcome.report;
  state_ = State::initial;
  t.state = state_;
  return t;
}

Turn StateMachine::hear(const std::string& text) {
  Turn t;
  t.heard = parse_command(text);
  const Command& c = t.heard;
  if (state_ == State::confirming) {
    if (c.kind == CommandKind::yes) return act(pending_, t);
    state_ = State::initial;
    t.state = state_;
    t.reply = c.kind == CommandKind::no ? "All right, I will not." : fmt::format("I expected yes or no, and heard '{}'. Say the command again.", c.text);
    return t;
  }
  if (c.kind == CommandKind::unknown || c.kind == CommandKind::yes || c.kind == CommandKind::no) {
    t.reply = c.text.empty() ? "I heard nothing I understand." : fmt::format("I did not understand '{}'.", c.text);
    t.state = state_;
    return t;
  }
  if (!params_.confirm) return act(c, t);
  pending_ = c;
  state_ = State::confirming;
  t.state = state_;
  t.reply = fmt::format("Did you say: {}?", c.text);
  return t;
}

Turn StateMachine::rejected(const std::string& why) {
  Turn t;
  state_ = State::initial;
  t.state = state_;
  t.reply = fmt::format("I could not hear that ({}). Please say it again.", why);
  return t;
}

}  // namespace ris::dialogue
