// From a command's tree (language/command.h) to what the arm does: each noun phrase resolved among the objects
// the robot sees, by the Imagination Core's predictions, then the actions in order.
//
// Resolving (the rules are the same for every predictor):
// - A singular ("the red circle") is the seen object nearest the prediction of its words, as in items 1–23.
// - An object *fits* words W when, for each word w of W and each rival r of w (a word never taught together with
//   w that shares a companion with it: "square" for "circle", "green" for "red"), the prediction of W is nearer
//   to it than the prediction of W with w replaced by r. A plural ("the squares", "all the circles") is every
//   seen object that fits, nearest first, less those that fit one of its exceptions.
// - "if there is NP" holds when a seen object fits NP; when none does, the robot says so and does nothing.
// - "instead of NP": the object NP resolves to is left out of the actions' candidates.
// - "A or B": the first that a seen object fits (A when neither does).
// - One action never uses a seen object twice: the object moved is not its own reference, a held object does
//   not touch itself, and "touch A and B" touches two objects.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "ris/language/command.h"

namespace ris::dialogue {

/// What resolving asks of perception and knowledge (the simulated robot, a real one, a test double).
class Resolver {
 public:
  virtual ~Resolver() = default;
  /// Objects seen [count].
  virtual std::size_t objects() const = 0;
  /// Per seen object, its distance to the prediction of `words` (recognition's metric; smaller is nearer).
  /// Throws InputError for words the robot cannot predict (one it was never taught).
  virtual std::vector<double> distances(const std::vector<std::string>& words) = 0;
  /// The rivals of a known word (see above); empty for a word with none.
  virtual std::vector<std::string> rivals(const std::string& word) = 0;
};

/// One motion of the arm.
struct Step {
  language::Verb verb = language::Verb::touch;
  std::size_t object = 0;                  ///< The seen object touched, or put somewhere.
  std::string description;                 ///< What the person called it ("the red circle", "the squares").
  std::optional<std::size_t> instrument;   ///< touch: the seen object held to touch with.
  std::string instrument_description;      ///< ... as the person called it.
  language::RelationWord relation;         ///< put: where.
  std::vector<std::size_t> references;     ///< put: the relation's objects ...
  std::vector<std::string> reference_descriptions;  ///< ... as the person called them.
  language::Manner manner = language::Manner::normal;
  bool operator==(const Step&) const = default;
};

struct Plan {
  bool ok = true;                  ///< false: the order cannot be done; `reply` says why.
  std::vector<Step> steps;         ///< In order; empty with ok when a condition did not hold.
  std::string reply;               ///< Said before acting: the condition's answer, a correction taken, or why not.
};

/// Resolves and orders `order`'s actions. Never throws for what perception and knowledge answer: an unknown word
/// or nothing to resolve to is a Plan that is not ok.
Plan plan(const language::Order& order, Resolver& resolver);

/// The seen objects `np` names by the rules above, nearest first, none of them in `excluded`: the nearest for a
/// singular, every one that fits for a plural; empty when none is left. Throws InputError as Resolver::distances
/// does.
std::vector<std::size_t> resolve(Resolver& resolver, const language::NounPhrase& np,
                                 const std::set<std::size_t>& excluded = {});

/// Whether seen object `i` fits `words` (the rule above); `distances` memoizes the resolver's answers per
/// description. Throws InputError as Resolver::distances does.
bool fits(Resolver& resolver, std::size_t i, const std::vector<std::string>& words,
          std::map<std::vector<std::string>, std::vector<double>>& distances);

}  // namespace ris::dialogue
