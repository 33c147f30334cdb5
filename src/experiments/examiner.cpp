#include "ris/experiments/examiner.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <set>

namespace ris::experiments {

using language::NounPhrase;

std::vector<std::string> tokens_named(const NounPhrase& np, const std::vector<sim::Token>& tokens) {
  auto fits = [&](const sim::Token& t, const std::vector<std::string>& words) {
    const auto have = sim::token_words(t);
    return std::all_of(words.begin(), words.end(),
                       [&](const std::string& w) { return std::find(have.begin(), have.end(), w) != have.end(); });
  };
  std::vector<std::string> out;
  for (const auto& t : tokens) {
    if (!fits(t, np.words)) continue;
    if (std::any_of(np.except.begin(), np.except.end(), [&](const NounPhrase& e) { return fits(t, e.words); })) continue;
    out.push_back(t.name);
  }
  return out;
}

std::map<std::string, Eigen::Vector3d> token_poses(const sim::SimWorld& world) {
  std::map<std::string, Eigen::Vector3d> out;
  for (const auto& t : world.scene().tokens) out[t.name] = world.body_position(t.name);
  return out;
}

namespace {

struct Touch {
  std::string token, by;  // by: "" for the finger or the arm, else the held token
  double speed;
};

bool contains(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

std::string names(const std::vector<std::string>& v) { return v.empty() ? std::string("none") : fmt::format("{}", fmt::join(v, ", ")); }

}  // namespace

OrderScore examine(const language::Order& said, const std::vector<sim::Token>& tokens, const OrderOutcome& o,
                   const ExaminerRules& rules) {
  std::set<std::string> token_names;
  for (const auto& t : tokens) token_names.insert(t.name);
  // The touches, in order: the finger's (or the arm's), and the held tokens'.
  std::vector<Touch> touches;
  for (const auto& c : o.contacts) {
    if (!token_names.count(c.geom)) continue;
    touches.push_back({c.geom, token_names.count(c.arm_geom) ? c.arm_geom : std::string(), c.tip_speed_m_s});
  }
  std::vector<std::string> by_finger;
  for (const auto& t : touches)
    if (t.by.empty() && !contains(by_finger, t.token)) by_finger.push_back(t.token);
  auto first_touch = [&](const std::string& token) {
    return std::size_t(std::find(by_finger.begin(), by_finger.end(), token) - by_finger.begin());
  };
  auto moved = [&](const std::string& token) {
    const auto b = o.before.find(token), a = o.after.find(token);
    return b != o.before.end() && a != o.after.end() && (a->second - b->second).norm() > rules.moved_m;
  };
  auto wrong = [](std::string why) { return OrderScore{false, std::move(why)}; };

  if (said.condition && tokens_named(*said.condition, tokens).empty()) {
    if (!by_finger.empty()) return wrong(fmt::format("there is no {}, yet it touched {}", said.condition->text(), names(by_finger)));
    for (const auto& t : tokens)
      if (moved(t.name)) return wrong(fmt::format("there is no {}, yet {} moved", said.condition->text(), t.name));
    return {true, ""};
  }
  std::set<std::string> may_touch, may_move, must_not;
  for (const auto& x : said.instead_of)
    for (const auto& n : tokens_named(x, tokens)) must_not.insert(n);
  if (said.correction)
    for (const auto& n : tokens_named(said.correction->said, tokens)) must_not.insert(n);
  std::vector<double> slow, quick;
  for (const auto& a : said.actions) {
    if (a.verb == language::Verb::touch && !a.instrument) {
      std::vector<std::vector<std::string>> sets;
      for (const auto& t : a.targets) sets.push_back(tokens_named(t.object, tokens));
      if (a.connective == language::Connective::any_of) {
        std::vector<std::size_t> done;
        for (std::size_t k = 0; k < sets.size(); ++k)
          if (std::any_of(sets[k].begin(), sets[k].end(), [&](const std::string& n) { return contains(by_finger, n); }))
            done.push_back(k);
        if (done.size() != 1) return wrong(fmt::format("'{}': it touched {} of the {} alternatives", a.text(), done.size(), sets.size()));
        for (const auto& n : sets[done[0]]) may_touch.insert(n);
        continue;
      }
      std::size_t last_first = 0;
      for (std::size_t k = 0; k < sets.size(); ++k) {
        const auto& t = a.targets[k];
        std::vector<std::string> hit;
        for (const auto& n : sets[k])
          if (contains(by_finger, n)) hit.push_back(n);
        if (t.object.plural ? hit.size() != sets[k].size() || sets[k].empty() : hit.empty())
          return wrong(fmt::format("{}: it touched {} of {}", t.object.text(), names(hit), names(sets[k])));
        std::size_t first = by_finger.size();
        for (const auto& n : hit) first = std::min(first, first_touch(n));
        if (k > 0 && first < last_first) return wrong(fmt::format("{} was touched before what was said first", t.object.text()));
        last_first = first;
        for (const auto& n : sets[k]) may_touch.insert(n);
        if (t.manner != language::Manner::normal)
          for (const auto& touch : touches)
            if (touch.by.empty() && contains(hit, touch.token))
              (t.manner == language::Manner::slowly ? slow : quick).push_back(touch.speed);
      }
    } else if (a.verb == language::Verb::touch) {
      const auto held = tokens_named(*a.instrument, tokens), targets = tokens_named(a.targets.at(0).object, tokens);
      bool ok = false;
      for (const auto& t : touches)
        ok = ok || (contains(held, t.by) && contains(targets, t.token) && contains(by_finger, t.by));
      if (!ok) return wrong(fmt::format("'{}': no held {} met {}", a.text(), names(held), names(targets)));
      for (const auto& n : held) may_touch.insert(n);
    } else {
      const auto candidates = tokens_named(a.targets.at(0).object, tokens);
      std::string x;
      double most = -1.0;
      for (const auto& n : candidates)
        if (const double d = (o.after.at(n) - o.before.at(n)).norm(); d > most) most = d, x = n;
      if (x.empty()) return wrong(fmt::format("there is no {}", a.targets[0].object.text()));
      std::vector<Eigen::Vector3d> refs;
      for (const auto& r : a.references) {
        auto named = tokens_named(r, tokens);
        std::erase(named, x);
        if (named.empty()) return wrong(fmt::format("there is no {}", r.text()));
        refs.push_back(o.after.at(named[0]));
      }
      const Eigen::Vector3d p = o.after.at(x), p0 = o.before.at(x);
      const double w = rules.width_m, on_table = sim::Token::kThickness / 2 + 0.002;
      const double table_z = std::min_element(o.after.begin(), o.after.end(), [](const auto& l, const auto& r) {
                               return l.second.z() < r.second.z();
                             })->second.z();
      const bool lies_on_table = p.z() < table_z + on_table;
      bool ok = false;
      const std::string& rel = a.relation.words;
      if (rel == "on") ok = (p - refs[0]).head<2>().norm() < w / 2 && p.z() > refs[0].z() + 0.002;
      else if (rel == "next to") ok = lies_on_table && (p - refs[0]).head<2>().norm() <= 2 * w;
      else if (rel == "away from") ok = lies_on_table && (p - refs[0]).head<2>().norm() - (p0 - refs[0]).head<2>().norm() >= 2 * w;
      else if (rel == "between" && refs.size() == 2) {
        const Eigen::Vector2d a0 = refs[0].head<2>(), ab = refs[1].head<2>() - a0, q = p.head<2>();
        const double along = (q - a0).dot(ab) / std::max(1e-12, ab.squaredNorm());
        const double across = std::abs(ab.x() * (q - a0).y() - ab.y() * (q - a0).x()) / std::max(1e-9, ab.norm());
        ok = lies_on_table && along >= 0.0 && along <= 1.0 && across <= 1.5 * w;  // its edge within a width
      } else {
        return wrong(fmt::format("the examiner has no rule for '{}'", rel));
      }
      if (!ok) return wrong(fmt::format("{} is not {} {}", x, rel, names([&] {
                                          std::vector<std::string> r;
                                          for (const auto& np : a.references) r.push_back(np.text());
                                          return r;
                                        }())));
      may_touch.insert(x);
      may_move.insert(x);
    }
  }
  for (const auto& n : by_finger) {
    if (must_not.count(n) && !may_touch.count(n)) return wrong(fmt::format("it touched {}, which it was not to", n));
    if (!may_touch.count(n)) return wrong(fmt::format("it touched {} too", n));
  }
  for (const auto& t : tokens)
    if (moved(t.name) && !may_move.count(t.name)) return wrong(fmt::format("{} moved", t.name));
  if (!slow.empty() && !quick.empty()) {
    const double fastest_slow = *std::max_element(slow.begin(), slow.end());
    const double slowest_quick = *std::min_element(quick.begin(), quick.end());
    if (fastest_slow > rules.slow_ratio * slowest_quick)
      return wrong(fmt::format("slowly at {:.3f} m/s is not at most half of quickly at {:.3f} m/s", fastest_slow, slowest_quick));
  }
  return {true, ""};
}

}  // namespace ris::experiments
