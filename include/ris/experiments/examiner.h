// The examiner of orders beyond touching (the Token Test's part 6 and new combinations of its templates): what a
// command asked, read from its tree with the simulator's knowledge of the layout, against what happened in the
// simulator. No item has a script: every command is scored by the same rules, written in the README before
// any run and the same for every predictor.
//
// A token fits a noun phrase when it has every word of it (sim::token_words); a plural is every token that fits,
// less its exceptions. From the simulator: the tokens' poses before and after, and the contact log (a token
// met by the finger or the arm is touched; by a held token, touched with it).
//  - touch A and B: every token named touched by the finger, in the order said (a singular: one that fits).
//  - touch A or B: the tokens of exactly one of them touched.
//  - touch A with B: B held (the finger met it) and B met A.
//  - put X on Y: X rests on Y's top face (over it by less than half a width, higher than Y).
//  - put X next to Y: a gap of at most one token width between their edges, X on the table.
//  - put X away from Y: X farther from Y than before by at least two token widths.
//  - put X between Y and Z: X by the segment YZ: along it (between Y and Z), its edge within one token width of
//    the segment (its centre within 1.5 widths), on the table.
//  - slowly / quickly: the fingertip's speed coming onto each slow target at most half its slowest onto a quick one.
//  - if there is N: when no token fits N, nothing may be touched or moved.
//  - instead of N, and a correction's first words: those tokens must not be touched.
//  - Nothing else: no token the order does not name, hold or put is touched, and none moves by more than 1 cm
//    but those put (a token touched with is brought back to within 1 cm).
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "ris/language/command.h"
#include "ris/sim/tabletop_scene.h"
#include "ris/sim/world.h"

namespace ris::experiments {

/// What the simulator saw of one order.
struct OrderOutcome {
  std::map<std::string, Eigen::Vector3d> before, after;  ///< Token name → its centre [m].
  std::vector<sim::Contact> contacts;                     ///< The contact log during the order.
};

struct OrderScore {
  bool right = false;
  std::string why;  ///< What was wrong ("" when right).
};

/// The examiner's rules' sizes.
struct ExaminerRules {
  double width_m = 0.06;         ///< One token width (a large token's) [m].
  double moved_m = 0.01;         ///< A token that moved more than this moved [m].
  double slow_ratio = 0.5;       ///< Slow at most this times quick.
};

/// The tokens `np` names on `tokens` (their words), in layout order.
std::vector<std::string> tokens_named(const language::NounPhrase& np, const std::vector<sim::Token>& tokens);

/// Scores `said` (the examiner's own parse of what the person said) against `outcome`.
OrderScore examine(const language::Order& said, const std::vector<sim::Token>& tokens, const OrderOutcome& outcome,
                   const ExaminerRules& rules = {});

/// Where every token of `world`'s scene is now.
std::map<std::string, Eigen::Vector3d> token_poses(const sim::SimWorld& world);

}  // namespace ris::experiments
