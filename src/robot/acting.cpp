// SimRobot's orders beyond touching (the command language's trees) and the spatial relations it learns.
#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "ris/core/error.h"
#include "ris/core/text.h"
#include "ris/features/names.h"
#include "ris/grounding/rivals.h"
#include "ris/robot/sim_robot.h"
#include "ris/vision/image_segmentation.h"

namespace ris::robot {

namespace {

// A seen object, for acting on it.
struct Seen {
  std::size_t index;               // into the perception's objects
  features::Placement placement;   // its top centre [m, robot frame] and width [m]
};

// The candidates: every seen object with a position and every recognition feature.
std::vector<Seen> seen_objects(const Perception& p, const std::vector<std::size_t>& seen_index) {
  std::vector<Seen> out;
  for (std::size_t i : seen_index) {
    const auto& o = p.seg.objects[i];
    namespace fn = features::name;
    double width = 0.0, reach = 0.0;
    if (vision::has_features(p.seg, i, {fn::metric_area, fn::area, fn::radius})) {
      const Eigen::VectorXd f = vision::object_features(p.seg, i, {fn::metric_area, fn::area, fn::radius});
      width = std::sqrt(std::max(0.0, f[0]));
      // The smallest circle around it, from pixels to metres at the object's own scale.
      if (f[1] > 0.0) reach = f[2] * std::sqrt(std::max(0.0, f[0]) / f[1]);
    }
    out.push_back({i, {*o.robot, width, reach}});
  }
  return out;
}

// Resolving against what the camera sees: distances to the predictor's predictions, rivals from the teachings.
class SeenResolver : public dialogue::Resolver {
 public:
  SeenResolver(inference::Predictor& predictor, const grounding::SemanticPointCloud& knowledge,
               const std::vector<features::SceneObject>& candidates, inference::Metric metric)
      : predictor_(predictor), knowledge_(knowledge), candidates_(candidates), metric_(metric) {}
  std::size_t objects() const override { return candidates_.size(); }
  std::vector<double> distances(const std::vector<std::string>& words) override {
    const inference::Prediction p = predictor_.predict(knowledge_, words);
    const inference::Ranking r = inference::recognize(p, knowledge_.schema(), candidates_, metric_);
    std::vector<double> d(candidates_.size(), std::numeric_limits<double>::infinity());
    for (const auto& m : r.matches) d[m.index] = m.distance;
    return d;
  }
  std::vector<std::string> rivals(const std::string& word) override {
    if (!rivals_) rivals_ = grounding::word_rivals(knowledge_);  // only plurals and conditions ask
    const auto it = rivals_->find(word);
    return it == rivals_->end() ? std::vector<std::string>{} : it->second;
  }

 private:
  inference::Predictor& predictor_;
  const grounding::SemanticPointCloud& knowledge_;
  const std::vector<features::SceneObject>& candidates_;
  inference::Metric metric_;
  std::optional<std::map<std::string, std::vector<std::string>>> rivals_;
};

std::string truth_of(const Perception& p, std::size_t i) { return p.truth.at(i); }

}  // namespace

void SimRobot::look() { looked_ = perceive(*world_, segmenter_); }

void SimRobot::set_relation_store(grounding::Store& store) {
  store.ensure_schema(features::relation_schema());
  relation_store_ = &store;
  relation_cloud_ = &store.cloud();
  relations_read_only_ = false;
}

void SimRobot::set_relation_knowledge(const grounding::SemanticPointCloud& relations) {
  if (!(relations.schema() == features::relation_schema()) && !relations.empty())
    throw InputError("sim robot: the relations given are not on the relation features (features::relation_schema())");
  relation_store_ = nullptr;
  relation_cloud_ = &relations;
  relations_read_only_ = true;
}

dialogue::Outcome SimRobot::act(const language::Order& order) {
  last_act_ = ActRecord{};
  last_act_.order = order;
  if (cloud_->empty()) return {false, "I know no words yet: show me something first (this is a ...)"};
  last_act_.perception = perceive(*world_, segmenter_);
  looked_ = last_act_.perception;
  const Perception& seen = last_act_.perception;
  std::vector<std::size_t> seen_index;
  const std::vector<features::SceneObject> candidates =
      vision::scene_objects(seen.seg, recognition_features(), true, &seen_index);
  const std::vector<Seen> objects = seen_objects(seen, seen_index);
  SeenResolver resolver(*predictor_, recognition_knowledge(), candidates, params_.metric);
  last_act_.plan = dialogue::plan(order, resolver);
  const dialogue::Plan& plan = last_act_.plan;
  if (!plan.ok) return {false, plan.reply};
  std::vector<std::string> done;
  auto outcome = [&](bool ok, const std::string& last) {
    std::vector<std::string> said;
    if (!plan.reply.empty()) said.push_back(plan.reply);
    if (!done.empty()) said.push_back("I " + fmt::format("{}", fmt::join(done, ", then ")));
    if (!last.empty()) said.push_back(last);
    std::string s;
    for (const auto& x : said) s += (s.empty() ? "" : ". ") + x;
    return dialogue::Outcome{ok, s};
  };
  const sim::TabletopScene& scene = world_->scene();
  const Eigen::Vector2d base(0.0, scene.arm_base_y);
  for (const dialogue::Step& step : plan.steps) {
    ActedStep a;
    a.step = step;
    const Seen& object = objects.at(step.object);
    a.object = truth_of(seen, object.index);
    sim::TouchParams tp = params_.touch;
    sim::CarryParams cp = params_.carry;
    if (step.manner == language::Manner::slowly) {
      tp.approach_speed_scale *= params_.slow_scale;
      tp.descent_speed_m_s *= params_.slow_scale;
      cp.speed_scale *= params_.slow_scale;
    } else if (step.manner == language::Manner::quickly) {
      tp.descent_speed_m_s *= params_.quick_descent_scale;
    }
    std::string failure;
    try {
      if (step.verb == language::Verb::touch && !step.instrument) {
        a.touch = world_->touch(object.placement.centre, tp);
        if (a.touch->status != sim::ActionStatus::done) failure = fmt::format("I could not touch {}: {}", step.description, a.touch->message);
        else if (done.empty() || done.back() != "touched " + step.description)  // a plural's tokens: said once
          done.push_back(fmt::format("touched {}", step.description));
      } else if (step.verb == language::Verb::touch) {
        const Seen& held = objects.at(*step.instrument);
        a.instrument = truth_of(seen, held.index);
        a.touch = world_->touch_with(held.placement.centre, object.placement.centre, cp);
        if (a.touch->status != sim::ActionStatus::done)
          failure = fmt::format("I could not touch {} with {}: {}", step.description, step.instrument_description, a.touch->message);
        else done.push_back(fmt::format("touched {} with {}", step.description, step.instrument_description));
      } else {
        std::vector<features::Placement> refs;
        for (std::size_t r : step.references) {
          refs.push_back(objects.at(r).placement);
          a.references.push_back(truth_of(seen, objects.at(r).index));
        }
        inference::TableSpace table;
        table.table_z = scene.table_height;
        // On the table, where the arm reaches and where the camera, as the robot believes it to be, sees all of the
        // object put there: its outline kept kViewMargin of the image in from the edges.
        table.min = Eigen::Vector2d(-scene.table_half_x + 0.04, -scene.table_half_y + 0.04);
        table.max = Eigen::Vector2d(scene.table_half_x - 0.04, scene.table_half_y - 0.04);
        const sim::CameraCalibration camera = world_->calibration();
        const Eigen::Isometry3d camera_from_robot = camera.robot_from_camera.inverse();
        const double width = scene.image_width, height = scene.image_height, table_z = scene.table_height;
        const double reach = object.placement.reach();
        table.allowed = [base, camera, camera_from_robot, width, height, table_z, reach](const Eigen::Vector2d& p) {
          // 5 cm inside the finger's farthest reach, so that the way there stays reachable too.
          const double d = (p - base).norm();
          if (d < sim::kArmReachMin_m || d > sim::kArmReachMax_m - 0.05) return false;
          constexpr double kViewMargin = 0.03;
          for (int k = 0; k < 8; ++k) {
            const double a = k * M_PI / 4;
            const Eigen::Vector2d q = p + reach * Eigen::Vector2d(std::cos(a), std::sin(a));
            const Eigen::Vector3d c = camera_from_robot * Eigen::Vector3d(q.x(), q.y(), table_z);
            if (c.z() <= 0.0) return false;
            const Eigen::Vector2d px = camera.intrinsics.project(c);
            if (px.x() < kViewMargin * width || px.x() > (1 - kViewMargin) * width || px.y() < kViewMargin * height ||
                px.y() > (1 - kViewMargin) * height)
              return false;
          }
          return true;
        };
        for (std::size_t k = 0; k < objects.size(); ++k)
          if (k != step.object && std::find(step.references.begin(), step.references.end(), k) == step.references.end())
            table.others.push_back(objects[k].placement);
        std::optional<inference::RelationModel> model;
        if (params_.relations.method == inference::RelationMethod::learnt) {
          try {
            model = inference::learn_relation(*relation_cloud_, step.relation.words, params_.relations);
          } catch (const UnknownWordError&) {
            return outcome(false, fmt::format("I have not been shown what '{0}' means: put something {0} something else "
                                              "and tell me 'this is {0} the ...'",
                                              step.relation.words));
          }
        }
        a.goal = inference::relation_goal(step.relation.words, object.placement, refs, table, model ? &*model : nullptr,
                                          params_.relations);
        if (!a.goal) {
          failure = fmt::format("I find no free place {} {}", step.relation.words, fmt::join(step.reference_descriptions, " and "));
        } else {
          a.carry = world_->carry(object.placement.centre, a.goal->centre, cp);
          if (a.carry->status != sim::ActionStatus::done) failure = fmt::format("I could not put {} there: {}", step.description, a.carry->message);
          else done.push_back(fmt::format("put {} {} {}", step.description, step.relation.words,
                                          fmt::join(step.reference_descriptions, " and ")));
        }
      }
      world_->move_to(world_->home());
    } catch (const InputError& e) {  // the arm refused the motion: said, not fatal
      failure = fmt::format("my arm failed: {}", e.what());
    } catch (const sim::SimulationError& e) {
      failure = fmt::format("my arm failed: {}", e.what());
    }
    a.done = failure.empty();
    last_act_.steps.push_back(std::move(a));
    if (!failure.empty()) return outcome(false, failure);
  }
  return outcome(true, "");
}

dialogue::Outcome SimRobot::teach_relation(const language::RelationWord& relation,
                                           const std::vector<language::NounPhrase>& references) {
  if (relations_read_only_ || (!relation_store_ && !store_))
    return {false, "I cannot learn in this session: my knowledge is read-only"};
  if (int(references.size()) != relation.references)
    return {false, fmt::format("'{}' is to {} object{}; you named {}", relation.words, relation.references,
                               relation.references == 1 ? "" : "s", references.size())};
  if (!looked_) {
    look();
    return {false, "I had not looked at the table before: I have now; move it again and tell me"};
  }
  if (cloud_->empty()) return {false, "I know no words yet: show me something first (this is a ...)"};
  const Perception before = *looked_;
  const Perception now = perceive(*world_, segmenter_);
  looked_ = now;
  // What the camera saw before and sees now, each with its recognition features in the knowledge's normalized
  // space (an object seen without depth is left out).
  const grounding::SemanticPointCloud& knowledge = recognition_knowledge();
  struct View {
    std::vector<features::SceneObject> candidates;
    std::vector<std::size_t> index;
    std::vector<Seen> objects;
    std::vector<Eigen::VectorXd> normalized;
  };
  auto view = [&](const Perception& p) {
    View v;
    v.candidates = vision::scene_objects(p.seg, recognition_features(), true, &v.index);
    v.objects = seen_objects(p, v.index);
    for (const auto& c : v.candidates) v.normalized.push_back(knowledge.schema().normalize(c.features));
    return v;
  };
  const View was = view(before), is = view(now);
  if (was.objects.empty() || is.objects.empty()) return {false, "I see nothing on the table"};
  // An object is where it was when something seen before lies within kMoved of it and looks the same (within
  // kLooks in the normalized features). The one moved is now where nothing that looks like it was (on a token,
  // the two are seen as one object that looks like neither); it came from the place nothing is near now.
  constexpr double kMoved = 0.015, kLooks = 0.08;
  auto change = [&](const View& from, std::size_t i, const View& to, bool by_looks) {
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < to.objects.size(); ++j) {
      const double moved = (from.objects[i].placement.centre - to.objects[j].placement.centre).head<2>().norm() / kMoved;
      const double looks = by_looks ? (from.normalized[i] - to.normalized[j]).norm() / kLooks : 0.0;
      least = std::min(least, std::max(moved, looks));
    }
    return least;
  };
  auto most_changed = [&](const View& from, const View& to, bool by_looks) {
    std::pair<std::size_t, double> best{0, -1.0};
    for (std::size_t i = 0; i < from.objects.size(); ++i)
      if (const double c = change(from, i, to, by_looks); c > best.second) best = {i, c};
    return best;
  };
  const auto [arrived, arrived_by] = most_changed(is, was, true);
  // The place left is the one nothing is near now: by position alone (the reference a token was put on is seen
  // changed too, but where it was).
  const auto [left, left_by] = most_changed(was, is, false);
  if (arrived_by < 1.0 || left_by < 1.0) return {false, "I saw nothing move: put it where you mean, then tell me"};
  RelationTeaching t;
  t.relation = relation.words;
  t.moved = truth_of(before, was.objects[left].index);
  t.before = was.objects[left].placement;
  t.after = {is.objects[arrived].placement.centre, t.before.width_m};
  // The references as they were before, when nothing covered them.
  SeenResolver resolver(*predictor_, knowledge, was.candidates, params_.metric);
  std::set<std::size_t> used = {left};
  try {
    for (const auto& np : references) {
      const std::vector<std::size_t> named = dialogue::resolve(resolver, np, used);  // as an order's references
      if (named.empty()) return {false, fmt::format("I see nothing else to be {} {}", relation.words, np.text())};
      used.insert(named.front());
      t.references.push_back(was.objects[named.front()].placement);
    }
    t.features = features::relation_features(t.before, t.after, t.references);
    const std::vector<std::string> key = {inference::relation_key(relation.words)};
    const grounding::Provenance from{"ris robot: this is " + relation.words, "", ""};
    t.push = relation_store_ ? relation_store_->push(key, t.features, from) : own_relations_.push(key, t.features, from);
  } catch (const InputError& e) {  // an unknown word, or the store refused (nothing was committed)
    return {false, fmt::format("I could not learn that: {}", e.what())};
  } catch (const StoreError& e) {
    return {false, fmt::format("I could not learn that: {}", e.what())};
  }
  std::vector<std::string> refs;
  for (const auto& np : references) refs.push_back(np.text());
  last_relation_ = std::move(t);
  return {true, fmt::format("I learned: {} {}", relation.words, fmt::join(refs, " and "))};
}

}  // namespace ris::robot
