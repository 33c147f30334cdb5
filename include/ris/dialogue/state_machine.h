// The robot's State Machine (thesis 3.3, Figure 3.3): it hears a command (text or recognized speech), repeats
// it and waits for "yes" or "no" (the confirmation can be switched off for scripted runs), then acts through a
// Robot: "this is a|the ..." grounds the words on the gazed object, "touch a|the ... [and a|the ...]" predicts,
// recognizes and touches, "imagine a|the ..." reconstructs and draws. Anything else goes back to the initial
// state with a reply saying what was not understood.
#pragma once

#include <string>
#include <vector>

#include "ris/core/config.h"

namespace ris::dialogue {

enum class CommandKind { teach, touch, imagine, yes, no, unknown };
std::string to_string(CommandKind k);

struct Command {
  CommandKind kind = CommandKind::unknown;
  /// The object descriptions: one for teach/imagine, one or two for touch. Articles and the generic nouns
  /// "token" and "one" are dropped ("touch a red one" → {"red"}).
  std::vector<std::vector<std::string>> descriptions;
  std::string text;  ///< As heard, normalized (lower case, single spaces).
};

/// Parses a command; an unparseable text is CommandKind::unknown (never an exception).
Command parse_command(const std::string& text);

/// What a command did, for the reply.
struct Outcome {
  bool ok = true;
  std::string report;  ///< E.g. "I touched the red circle", or why not.
};

/// What the State Machine acts on (the simulated robot, a real one, a test double).
class Robot {
 public:
  virtual ~Robot() = default;
  virtual Outcome teach(const std::vector<std::string>& words) = 0;
  virtual Outcome touch(const std::vector<std::vector<std::string>>& descriptions) = 0;
  virtual Outcome imagine(const std::vector<std::string>& words) = 0;
};

enum class State { initial, confirming };
std::string to_string(State s);

struct StateMachineParams {
  bool confirm = true;  ///< Repeat the command and wait for yes / no before acting (thesis). Off for scripts.

  template <class V>
  void fields(V& v) {
    v("confirm", confirm);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static StateMachineParams from_json(const nlohmann::json& j, const std::string& path = "state_machine") {
    return config::from_json<StateMachineParams>(j, path);
  }
};

/// One exchange: what was heard, the robot's reply, and the state after it.
struct Turn {
  Command heard;
  std::string reply;
  State state = State::initial;
  bool acted = false;    ///< The robot acted on this turn.
  Outcome outcome;       ///< When it acted.
};

class StateMachine {
 public:
  explicit StateMachine(Robot& robot, StateMachineParams params = {});
  /// Feeds one utterance (text, or the recognizer's words).
  Turn hear(const std::string& text);
  /// Audio that could not be used (silence, noise, ...): back to the initial state, with a reply saying so.
  Turn rejected(const std::string& why);
  State state() const { return state_; }

 private:
  Turn act(const Command& c, Turn t);
  Robot& robot_;
  StateMachineParams params_;
  State state_ = State::initial;
  Command pending_;
};

}  // namespace ris::dialogue
