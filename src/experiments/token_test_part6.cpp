// The Token Test's part 6 (items 24–36): the relations taught in training, and the items acted and examined.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <random>
#include <set>

#include "ris/core/error.h"
#include "ris/core/seed.h"
#include "ris/experiments/examiner.h"
#include "ris/sim/hand_eye.h"
#include "token_test_person.h"

namespace ris::experiments {

namespace detail {

sim::TabletopScene part6_scene(const sim::TabletopScene& scene) {
  sim::TabletopScene s = without_small_tokens(scene);
  s.free_tokens = true;
  return s;
}

namespace {

constexpr double kWidth = 0.06;  // a large token [m]

std::string the(const sim::Token& t) {
  return fmt::format("the {} {}", t.color, t.shape == sim::TokenShape::disc ? "circle" : "square");
}

Eigen::Vector4d yaw_quaternion(double deg) {
  const double h = deg * M_PI / 360.0;
  return {std::cos(h), 0.0, 0.0, std::sin(h)};
}

// Four distinct large tokens at random places at least 11 cm apart, in the test's world and camera.
sim::TabletopScene relation_table(std::mt19937_64& rng, const sim::TabletopScene& test, std::uint64_t view_seed) {
  sim::TabletopScene s = sim::randomize_view(sim::TabletopScene{}, view_seed);
  sim::put_in_world(s, test.world);
  s.imperfections = test.imperfections;
  s.free_tokens = true;
  std::vector<std::pair<std::string, sim::TokenShape>> kinds;
  for (const char* c : {"red", "black", "yellow", "white", "green"})
    for (const auto shape : {sim::TokenShape::disc, sim::TokenShape::square}) kinds.emplace_back(c, shape);
  std::shuffle(kinds.begin(), kinds.end(), rng);
  std::uniform_real_distribution<double> x(-0.2, 0.2), y(-0.1, 0.16), yaw(0.0, 90.0);
  while (s.tokens.size() < 4) {
    sim::Token t;
    t.color = kinds[s.tokens.size()].first;
    t.shape = kinds[s.tokens.size()].second;
    t.name = sim::default_token_name(t);
    t.x = x(rng), t.y = y(rng);
    t.yaw_deg = t.shape == sim::TokenShape::square ? yaw(rng) : 0.0;
    if (std::all_of(s.tokens.begin(), s.tokens.end(), [&](const sim::Token& o) { return std::hypot(o.x - t.x, o.y - t.y) >= 0.11; }))
      s.tokens.push_back(t);
  }
  return s;
}

// Where the person puts `moved` to show `relation` to `refs`, or nullopt when that place is not free.
std::optional<Eigen::Vector2d> demonstration(const std::string& relation, const sim::Token& moved,
                                             const std::vector<const sim::Token*>& refs, const sim::TabletopScene& s,
                                             std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector2d m(moved.x, moved.y), r(refs[0]->x, refs[0]->y);
  Eigen::Vector2d p;
  if (relation == "on") {
    p = r + Eigen::Vector2d(0.008 * (u(rng) - 0.5), 0.008 * (u(rng) - 0.5));
  } else if (relation == "next to") {
    const double a = 2 * M_PI * u(rng), d = kWidth * (1.3 + 0.4 * u(rng));
    p = r + d * Eigen::Vector2d(std::cos(a), std::sin(a));
  } else if (relation == "away from") {
    p = m + (m - r).normalized() * kWidth * (2.5 + u(rng));
  } else {
    const Eigen::Vector2d r2(refs.at(1)->x, refs[1]->y), along = r2 - r;
    if (along.norm() < 0.2) return std::nullopt;
    p = r + (0.4 + 0.2 * u(rng)) * along + Eigen::Vector2d(-along.y(), along.x()).normalized() * kWidth * 0.3 * (u(rng) - 0.5);
  }
  if (std::abs(p.x()) > 0.25 || p.y() < -0.15 || p.y() > 0.22) return std::nullopt;
  for (const auto& o : s.tokens) {
    if (o.name == moved.name || (relation == "on" && o.name == refs[0]->name)) continue;
    if ((Eigen::Vector2d(o.x, o.y) - p).norm() < 0.095) return std::nullopt;
  }
  return p;
}

}  // namespace

void train_relations(const TokenTestParams& params, Person& person, robot::SimRobot& teacher, sim::SimWorld& full,
                     TokenTestResult& r, const Say& say) {
  std::mt19937_64 rng(derive_seed(params.seed, "relation training"));
  std::uint64_t table_number = 0;
  for (const auto& relation : language::default_relations())
    for (int k = 0; k < params.relation_demonstrations; ++k) {
      // A table and a demonstration on it that fits (the place the relation puts the token is free).
      sim::TabletopScene table;
      const sim::Token* moved = nullptr;
      std::vector<const sim::Token*> refs;
      std::optional<Eigen::Vector2d> place;
      while (!place) {
        table = relation_table(rng, r.scene, derive_seed(derive_seed(params.seed, "relation view"), table_number++));
        for (int attempt = 0; attempt < 20 && !place; ++attempt) {
          std::vector<const sim::Token*> order;
          for (const auto& t : table.tokens) order.push_back(&t);
          std::shuffle(order.begin(), order.end(), rng);
          moved = order[0];
          refs.assign(order.begin() + 1, order.begin() + 1 + relation.references);
          place = demonstration(relation.words, *moved, refs, table, rng);
        }
      }
      sim::SimWorld world(table);
      r.calibration_error_m = std::max(r.calibration_error_m, sim::carry_calibration_to(world, full));
      teacher.set_world(world);
      teacher.look();
      const double z = table.table_height + sim::Token::kThickness * (relation.words == "on" ? 1.5 : 0.5);
      world.place(moved->name, Eigen::Vector3d(place->x(), place->y(), z), yaw_quaternion(moved->yaw_deg));
      world.wait(0.5);
      RelationDemonstration d;
      d.relation = relation.words;
      d.moved = moved->name;
      d.said = "this is " + relation.words;
      for (std::size_t i = 0; i < refs.size(); ++i) {
        d.said += (i ? " and " : " ") + the(*refs[i]);
        d.references.push_back(refs[i]->name);
      }
      const auto [turn, heard] = person.command(d.said);
      d.heard = heard;
      d.taught = turn.acted && turn.outcome.ok;
      d.reply = turn.outcome.report;
      say(fmt::format("shown '{}': {}", d.said, turn.reply));
      r.relation_training.push_back(std::move(d));
      teacher.set_world(full);  // this table is gone
    }
}

}  // namespace detail

std::vector<TokenTestItem> part6_combinations(const sim::TabletopScene& scene, int count, std::uint64_t seed) {
  if (count < 0 || count > 500) throw InputError(fmt::format("token test: combinations = {} must be in 0..500", count));
  if (count == 0) return {};
  std::vector<sim::Token> tokens = detail::part6_scene(scene).tokens;
  if (tokens.size() < 4) throw InputError(fmt::format("token test: combinations need 4 large tokens; the layout has {}", tokens.size()));
  std::set<std::string> colours;
  for (const auto& t : tokens) colours.insert(t.color);
  if (colours.size() < 2)
    throw InputError(fmt::format("token test: combinations need large tokens of two colours; the layout's are all {}", *colours.begin()));
  using detail::kWidth, detail::the;
  std::mt19937_64 rng(derive_seed(seed, "part 6 combinations"));
  auto pick = [&](std::vector<const sim::Token*> not_these) {
    std::vector<const sim::Token*> free;
    for (const auto& t : tokens)
      if (std::find(not_these.begin(), not_these.end(), &t) == not_these.end()) free.push_back(&t);
    return free[std::uniform_int_distribution<std::size_t>(0, free.size() - 1)(rng)];
  };
  auto one_of = [&](const std::vector<std::string>& v) { return v[std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng)]; };
  const std::vector<std::string> colour_list(colours.begin(), colours.end());
  // Two plurals that share no token: the shapes, or two colours.
  auto two_plurals = [&] {
    if (std::bernoulli_distribution(0.5)(rng)) {
      std::vector<std::string> p = {"the squares", "the circles"};
      std::shuffle(p.begin(), p.end(), rng);
      return p;
    }
    std::vector<std::string> c = colour_list;
    std::shuffle(c.begin(), c.end(), rng);
    return std::vector<std::string>{fmt::format("the {} {}", c[0], one_of({"ones", "tokens"})),
                                    fmt::format("the {} {}", c[1], one_of({"ones", "tokens"}))};
  };
  std::set<std::string> asked;
  for (const auto& item : token_test_items()) asked.insert(item.text);
  std::vector<TokenTestItem> out;
  for (int attempt = 0; int(out.size()) < count; ++attempt) {
    if (attempt > 100 * (count + 1)) throw InputError(fmt::format("token test: cannot make {} distinct combinations of this layout", count));
    const sim::Token* x = pick({});
    const sim::Token* y = pick({x});
    const sim::Token* z = pick({x, y});
    std::string text;
    switch (attempt % 13) {  // the templates of items 24 to 36, in their order
      case 0: text = fmt::format("put {} on {}", the(*x), the(*y)); break;
      case 1: text = fmt::format("touch {} with {}", the(*x), the(*y)); break;
      case 2: text = fmt::format("touch {} and {}", the(*x), the(*y)); break;
      case 3: text = fmt::format("touch {} or {}", the(*x), the(*y)); break;
      case 4: text = fmt::format("put {} away from {}", the(*x), the(*y)); break;
      case 5:  // half of them about a token on the table, half about one that is not (the blue tokens are not)
        text = std::bernoulli_distribution(0.5)(rng)
                   ? fmt::format("if there is a {} {}, touch {}", y->color, y->shape == sim::TokenShape::disc ? "circle" : "square", the(*x))
                   : fmt::format("if there is a blue {}, touch {}", one_of({"circle", "square"}), the(*x));
        break;
      case 6: text = fmt::format("put {} next to {}", the(*x), the(*y)); break;
      case 7: {
        const auto p = two_plurals();
        const bool slow_first = std::bernoulli_distribution(0.5)(rng);
        text = fmt::format("touch {} {} and {} {}", p[0], slow_first ? "slowly" : "quickly", p[1], slow_first ? "quickly" : "slowly");
        break;
      }
      case 8:  // between two tokens far enough apart for one between them
        if (std::hypot(y->x - z->x, y->y - z->y) < 3 * kWidth) continue;
        text = fmt::format("put {} between {} and {}", the(*x), the(*y), the(*z));
        break;
      case 9:
        text = fmt::format("touch all the {}, except the {} one", one_of({"circles", "squares"}), x->color);
        break;
      case 10: text = fmt::format("touch {} - no - {}", the(*x), the(*y)); break;
      case 11: text = fmt::format("instead of {}, touch {}", the(*x), the(*y)); break;
      default: text = fmt::format("in addition to touching {}, touch {}", the(*x), the(*y)); break;
    }
    if (!asked.insert(text).second) continue;  // one of the 36, or made before
    out.push_back({kItemCount + int(out.size()) + 1, 6, text});
  }
  return out;
}

namespace detail {

TokenTestAnswer act_item(const TokenTestItem& item, const std::function<std::pair<dialogue::Turn, std::string>()>& command,
                         robot::SimRobot& robot, const sim::TabletopScene& scene, const sim::CameraCalibration& calibration,
                         sim::SimWorld& rest, bool views) {
  TokenTestAnswer a;
  a.item = item;
  const language::Order said = dialogue::parse_command(item.text).order;
  for (int presentation = 0; presentation < 2; ++presentation) {
    sim::SimWorld world(scene);
    world.set_calibration(calibration);
    robot.set_world(world);
    OrderOutcome o;
    o.before = token_poses(world);
    if (views && presentation == 0) a.before = world.render().bgr.clone();
    world.clear_contact_log();
    const auto [turn, heard] = command();
    world.wait(0.3);  // what was put down settles
    o.contacts = world.contact_log();
    o.after = token_poses(world);
    const OrderScore s = turn.acted ? examine(said, scene.tokens, o) : OrderScore{false, "the robot never acted"};
    if (presentation == 0) {
      a.heard = heard;
      a.reply = turn.outcome.report;
      for (const auto& st : robot.last_act().steps) {
        std::string line = fmt::format("{} {}", language::to_string(st.step.verb), st.object.empty() ? "?" : st.object);
        if (!st.instrument.empty()) line += " with " + st.instrument;
        if (st.step.verb == language::Verb::put) line += " " + st.step.relation.words + " " + fmt::format("{}", fmt::join(st.references, " and "));
        if (st.step.manner != language::Manner::normal) line += " " + language::to_string(st.step.manner);
        if (!st.done) line += " (failed)";
        a.done.push_back(line);
      }
      for (const auto& t : robot.last_touch())  // the thesis' "touch A and B"
        a.done.push_back("touch " + (t.touched.empty() ? std::string("nothing") : t.touched));
      if (views) a.after = world.render().bgr.clone();
    }
    robot.set_world(rest);
    if (s.right) {
      a.score = presentation == 0 ? 1.0 : 0.5;
      break;
    }
    (presentation == 0 ? a.wrong : a.wrong_again) = s.why;
  }
  return a;
}

}  // namespace detail

}  // namespace ris::experiments
