// What a command means, as a tree: the parse of the words heard (language/grammar.h) turned into actions on
// noun phrases, with the logic around them. The noun phrases hold the person's own words; which objects they
// are is for perception and the Imagination Core to say (dialogue/plan.h).
//
//   order      = [if there is NP] [instead of NP | ACTION] [in addition to ACTION] ACTION [no NP]
//   ACTION     = touch TARGET (and|or TARGET)* [with NP]  |  put NP [MANNER] RELATION NP [and NP]
//   TARGET     = NP [slowly | quickly]
//   NP         = a|an|the WORDS [one|token]  |  [all] the WORDS PLURAL [except NP]  ("if there are": [any] WORDS PLURAL)
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "ris/language/grammar.h"

namespace ris::language {

/// How fast the arm moves for a target.
enum class Manner { normal, slowly, quickly };
std::string to_string(Manner m);

struct NounPhrase {
  /// The property words, plurals made singular ("the red squares" → red, square). An exception's own words are
  /// joined with its plural's ("all the circles except the green one" → except {green, circle}).
  std::vector<std::string> words;
  bool plural = false;    ///< "the squares", "all the circles": every seen object that fits.
  bool all = false;       ///< Said with "all".
  bool definite = true;   ///< "the" (a singular's article; plurals are definite).
  std::vector<NounPhrase> except;  ///< Objects the plural leaves out.
  /// As a person would say it: "the red circle", "all the circles except the green circle".
  std::string text() const;
  bool operator==(const NounPhrase&) const = default;
};

struct Target {
  NounPhrase object;
  Manner manner = Manner::normal;
  bool operator==(const Target&) const = default;
};

enum class Verb { touch, put };
std::string to_string(Verb v);

/// How several targets of one "touch" combine.
enum class Connective { all_of, any_of };

struct Action {
  Verb verb = Verb::touch;
  /// touch: one or more (every one for all_of, one of them for any_of); put: exactly one, the object moved.
  std::vector<Target> targets;
  Connective connective = Connective::all_of;
  std::optional<NounPhrase> instrument;  ///< "touch A with B": B is picked up and A touched with it.
  RelationWord relation;                 ///< put: where to ("on", "between").
  std::vector<NounPhrase> references;    ///< put: the objects of the relation (two for "between").
  std::string text() const;              ///< "touch the red circle slowly and the green square"
  bool operator==(const Action&) const = default;
};

/// The person took a noun phrase back: "touch the red circle - no - the white square".
struct Correction {
  NounPhrase said, meant;
  bool operator==(const Correction&) const = default;
};

/// A command to act: its actions, done in order, and the logic around them.
struct Order {
  std::vector<Action> actions;              ///< "in addition to A, B": A then B.
  std::optional<NounPhrase> condition;      ///< "if there is a blue circle": act only when one is seen.
  std::vector<NounPhrase> instead_of;       ///< "instead of X (or touching X)": X is not to be acted on.
  std::optional<Correction> correction;
  std::string text() const;
  bool operator==(const Order&) const = default;
};

enum class CommandType { teach, teach_relation, imagine, order, yes, no, unknown };
std::string to_string(CommandType t);

struct ParsedCommand {
  CommandType type = CommandType::unknown;
  std::string text;                       ///< The words as heard, joined by single spaces.
  NounPhrase object;                      ///< teach, imagine: the object described.
  RelationWord relation;                  ///< teach_relation: "this is next to the red circle".
  std::vector<NounPhrase> references;     ///< teach_relation: the reference objects.
  Order order;                            ///< order.
  std::string error;                      ///< unknown: why, naming the word where it went wrong.
};

/// The command `text` means under `grammar`: lower-cased, split into words (punctuation and dashes separate
/// words). Never throws for what a person says: a text that is no command is CommandType::unknown with an error
/// naming the first word the templates could not take, or the logic that does not hold ("and" mixed with "or",
/// a relation without its references, an exception to a singular).
ParsedCommand parse(const Grammar& grammar, const std::string& text);

}  // namespace ris::language
