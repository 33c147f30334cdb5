// The robot's State Machine (thesis 3.3, Figure 3.3): it hears a command (text or recognized speech), repeats
// it and waits for "yes" or "no" (the confirmation can be switched off for scripted runs), then acts through a
// Robot. Commands are parsed by the command language (language/command.h): "this is a|the ..." grounds the words
// on the gazed object, "touch a|the ... [and a|the ...]" predicts, recognizes and touches (the thesis' commands,
// as before), "imagine a|the ..." reconstructs and draws, "this is next to the ..." teaches a spatial relation on
// the object just moved, and every other order of the templates (put, touch with, plurals, or, if there is,
// instead of, in addition to, corrections, slowly and quickly) goes to the Robot as a tree. Anything else goes back
// to the initial state with a reply saying what was not understood.
#pragma once

#include <string>
#include <vector>

#include "ris/core/config.h"
#include "ris/language/command.h"

namespace ris::dialogue {

enum class CommandKind { teach, touch, imagine, order, teach_relation, yes, no, unknown };
std::string to_string(CommandKind k);

struct Command {
  CommandKind kind = CommandKind::unknown;
  /// The object descriptions: one for teach/imagine, one or more for touch. Articles and the generic nouns
  /// "token" and "one" are dropped ("touch a red one" → {"red"}).
  std::vector<std::vector<std::string>> descriptions;
  std::string text;  ///< As heard, normalized (lower case, single spaces).
  language::Order order;                         ///< order: the tree.
  language::RelationWord relation;               ///< teach_relation: the relation ...
  std::vector<language::NounPhrase> references;  ///< ... and the objects it is to.
  std::string error;                             ///< unknown: why (empty for no words).
};

/// Parses a command with the templates; every word that is not the templates' own or a relation's may be a
/// property word (typed text can teach words never heard). An unparseable text is CommandKind::unknown (never
/// an exception). "touch" of singular objects and nothing else is CommandKind::touch, the thesis' command; every
/// other order is CommandKind::order.
/// Commands in another language (language/language.h) are parsed by its table: the tree is the same.
Command parse_command(const std::string& text, const std::vector<language::RelationWord>& relations = language::default_relations(),
                      const language::Language& language = language::english());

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
  /// Any other order of the command language: resolve its noun phrases among what is seen (dialogue/plan.h) and
  /// act. A robot that cannot act on objects says so.
  virtual Outcome act(const language::Order& order) { return {false, fmt_cannot("act on objects (" + order.text() + ")")}; }
  /// "this is next to the red circle": the object just moved is `relation` to `references`. A robot that cannot
  /// learn relations says so.
  virtual Outcome teach_relation(const language::RelationWord& relation, const std::vector<language::NounPhrase>& references) {
    (void)references;
    return {false, fmt_cannot("learn where things are put (" + relation.words + ")")};
  }

 protected:
  static std::string fmt_cannot(const std::string& what) { return "I cannot " + what; }
};

enum class State { initial, confirming };
std::string to_string(State s);

struct StateMachineParams {
  bool confirm = true;  ///< Repeat the command and wait for yes / no before acting (thesis). Off for scripts.
  /// The language commands are said in: "en", "es" or a language table's JSON file (language/language.h).
  std::string language = "en";

  template <class V>
  void fields(V& v) {
    v("confirm", confirm)("language", language);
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
  /// Whether it repeats a command and waits for yes or no before acting (StateMachineParams::confirm).
  bool confirms() const { return params_.confirm; }
  const language::Language& language() const { return language_; }

 private:
  Turn act(const Command& c, Turn t);
  Robot& robot_;
  StateMachineParams params_;
  language::Language language_;
  State state_ = State::initial;
  Command pending_;
};

}  // namespace ris::dialogue
