#include "ris/dialogue/plan.h"

#include <algorithm>
#include <fmt/format.h>
#include <numeric>
#include <set>

#include "ris/core/error.h"

namespace ris::dialogue {

using language::Action;
using language::NounPhrase;
using language::Verb;

namespace {

using Memo = std::map<std::vector<std::string>, std::vector<double>>;

const std::vector<double>& distances_of(Resolver& r, const std::vector<std::string>& words, Memo& memo) {
  auto it = memo.find(words);
  if (it == memo.end()) {
    std::vector<double> d = r.distances(words);
    if (d.size() != r.objects())
      throw InputError(fmt::format("plan: the resolver gave {} distances for {} objects seen", d.size(), r.objects()));
    it = memo.emplace(words, std::move(d)).first;
  }
  return it->second;
}

// "the red circle" → "red circle", "all the squares" → "squares".
std::string bare(const NounPhrase& np) {
  const std::string t = np.text();
  for (const char* det : {"all the ", "the ", "a "})
    if (t.rfind(det, 0) == 0) return t.substr(std::string(det).size());
  return t;
}

std::vector<std::size_t> resolve_with(Resolver& r, const NounPhrase& np, const std::set<std::size_t>& excluded, Memo& memo) {
  std::vector<std::size_t> order(r.objects());
  std::iota(order.begin(), order.end(), 0);
  if (!np.words.empty()) {
    const auto& d = distances_of(r, np.words, memo);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return d[a] < d[b]; });
  }
  std::vector<std::size_t> out;
  for (std::size_t i : order) {
    if (excluded.count(i)) continue;
    if (np.plural) {
      if (!fits(r, i, np.words, memo)) continue;
      if (std::any_of(np.except.begin(), np.except.end(), [&](const NounPhrase& e) { return fits(r, i, e.words, memo); }))
        continue;
    }
    out.push_back(i);
    if (!np.plural) break;
  }
  return out;
}

// Why a phrase resolves to nothing; thrown inside planning, said in the reply.
struct Unresolved {
  std::string why;
};

class Planner {
 public:
  explicit Planner(Resolver& r) : r_(r) {}

  // Seen objects `np` names, nearest first, none of them in `excluded`; throws Unresolved when none.
  std::vector<std::size_t> resolve(const NounPhrase& np, const std::set<std::size_t>& excluded) {
    std::vector<std::size_t> out = resolve_with(r_, np, excluded, memo_);
    if (out.empty())
      throw Unresolved{r_.objects() == 0 ? std::string("I see nothing")
                                         : fmt::format("I see no {}", np.plural ? bare(np) : "other one for " + np.text())};
    return out;
  }

  bool any_fits(const NounPhrase& np) {
    for (std::size_t i = 0; i < r_.objects(); ++i)
      if (fits(r_, i, np.words, memo_)) return true;
    return false;
  }

  void add(const Action& a, const std::set<std::size_t>& avoided, std::vector<Step>& steps) {
    std::set<std::size_t> used = avoided;
    auto one = [&](const NounPhrase& np) {
      const std::size_t i = resolve(np, used).front();
      used.insert(i);
      return i;
    };
    if (a.verb == Verb::put) {
      Step s;
      s.verb = Verb::put;
      s.object = one(a.targets.at(0).object);
      s.description = a.targets[0].object.text();
      s.manner = a.targets[0].manner;
      s.relation = a.relation;
      for (const auto& ref : a.references) {
        s.references.push_back(one(ref));
        s.reference_descriptions.push_back(ref.text());
      }
      steps.push_back(std::move(s));
      return;
    }
    std::optional<std::size_t> held;
    if (a.instrument) held = one(*a.instrument);
    std::vector<const language::Target*> chosen;
    if (a.connective == language::Connective::any_of) {
      chosen.push_back(&a.targets.at(0));
      for (const auto& t : a.targets)
        if (any_fits(t.object)) {
          chosen[0] = &t;
          break;
        }
    } else {
      for (const auto& t : a.targets) chosen.push_back(&t);
    }
    for (const language::Target* t : chosen)
      for (std::size_t i : resolve(t->object, used)) {
        used.insert(i);
        Step s;
        s.verb = Verb::touch;
        s.object = i;
        s.description = t->object.text();
        s.instrument = held;
        if (a.instrument) s.instrument_description = a.instrument->text();
        s.manner = t->manner;
        steps.push_back(std::move(s));
      }
  }

 private:
  Resolver& r_;
  Memo memo_;
};

std::string capitalized(std::string s) {
  if (!s.empty() && s[0] >= 'a' && s[0] <= 'z') s[0] = char(s[0] - 'a' + 'A');
  return s;
}

}  // namespace

std::vector<std::size_t> resolve(Resolver& resolver, const NounPhrase& np, const std::set<std::size_t>& excluded) {
  Memo memo;
  return resolve_with(resolver, np, excluded, memo);
}

bool fits(Resolver& resolver, std::size_t i, const std::vector<std::string>& words, Memo& memo) {
  if (words.empty()) return true;
  const double own = distances_of(resolver, words, memo).at(i);
  for (std::size_t k = 0; k < words.size(); ++k)
    for (const auto& rival : resolver.rivals(words[k])) {
      if (std::find(words.begin(), words.end(), rival) != words.end()) continue;
      std::vector<std::string> other = words;
      other[k] = rival;
      if (distances_of(resolver, other, memo).at(i) <= own) return false;
    }
  return true;
}

Plan plan(const language::Order& order, Resolver& resolver) {
  Plan p;
  Planner planner(resolver);
  std::vector<std::string> said;
  try {
    if (order.correction)
      said.push_back(fmt::format("{}, not {}", capitalized(order.correction->meant.text()), order.correction->said.text()));
    if (order.condition) {
      if (!planner.any_fits(*order.condition)) {
        p.reply = fmt::format("There {} no {}, so I do nothing", order.condition->plural ? "are" : "is",
                              bare(*order.condition));
        return p;
      }
      said.push_back(fmt::format("I see {}", order.condition->text()));
    }
    std::set<std::size_t> avoided;
    for (const auto& x : order.instead_of)
      for (std::size_t i : planner.resolve(x, {})) avoided.insert(i);
    for (const auto& a : order.actions) planner.add(a, avoided, p.steps);
  } catch (const Unresolved& u) {
    p.ok = false;
    p.steps.clear();
    said.push_back(u.why);
  } catch (const InputError& e) {
    p.ok = false;
    p.steps.clear();
    said.push_back(e.what());
  }
  for (const auto& s : said) p.reply += (p.reply.empty() ? "" : ". ") + s;
  return p;
}

}  // namespace ris::dialogue
