#include "ris/robot/sim_robot.h"
#include "ris/features/names.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "ris/core/error.h"
#include "ris/core/text.h"
#include "ris/reconstruction/imagine.h"
#include "ris/vision/image_features.h"
#include "ris/vision/overlay.h"

namespace ris::robot {

namespace fn = features::name;


const std::vector<std::string>& thesis_token_features() {
  static const std::vector<std::string> f = {fn::metric_area, fn::rectangularity, fn::h_mean, fn::s_mean, fn::v_mean};
  return f;
}

const std::vector<std::string>& token_features() {
  static const std::vector<std::string> f = {fn::metric_area, fn::rectangularity, fn::h_mean,      fn::s_mean,
                                             fn::v_mean,            fn::aspect_ratio,   fn::solidity,
                                             fn::circularity};
  return f;
}

SimRobotParams robot_for_store(const features::FeatureSchema& store_schema) {
  SimRobotParams p;
  p.features = vision::object_feature_subset(store_schema);
  const auto& five = thesis_token_features();
  const bool has_five = std::all_of(five.begin(), five.end(), [&](const std::string& f) {
    return std::find(p.features.begin(), p.features.end(), f) != p.features.end();
  });
  p.recognition_features = has_five ? five : std::vector<std::string>{};
  return p;
}

grounding::SemanticPointCloud project(const grounding::SemanticPointCloud& cloud, const std::vector<std::string>& names) {
  grounding::SemanticPointCloud out;
  out.set_schema(cloud.schema().select(names));
  for (const auto& p : cloud.pushes()) out.push(p.words, cloud.schema().select(p.features, names), p.provenance);
  return out;
}

void SimRobotParams::validate() const {
  if (features.empty()) throw InputError("sim robot: no features to ground on");
  vision::object_feature_schema(64, 48).select(features);  // names an unknown feature
  for (const auto& f : recognition_features)
    if (std::find(features.begin(), features.end(), f) == features.end())
      throw InputError(fmt::format("sim robot: the recognition feature '{}' is not among the features grounded ({})", f,
                                   fmt::join(features, ", ")));
  if (segmentation) segmentation->validate();
  drawing.validate();
  imagination.validate();
  if (!(canvas_px_per_m >= 100.0 && canvas_px_per_m <= 5000.0))
    throw InputError(fmt::format("sim robot: canvas_px_per_m = {} must be in 100..5000 px/m", canvas_px_per_m));
}

Perception perceive(sim::SimWorld& world, vision::ImageSegmenter& segmenter) {
  Perception p;
  segmenter.segment(world.render(), p.seg);
  // Where the scene's objects are now (free tokens move), their tops for what the camera sees of them.
  std::vector<std::pair<std::string, Eigen::Vector3d>> now;
  for (const auto& o : world.scene().objects()) {
    Eigen::Vector3d c = o.centre;
    try {
      c = world.body_position(o.name);
    } catch (const InputError&) {  // an object without a body of its name keeps its layout's place
    }
    now.emplace_back(o.name, c);
  }
  for (const auto& o : p.seg.objects) {
    std::string truth;
    if (o.robot) {
      double best = INFINITY;
      for (const auto& [name, c] : now) {
        const double xy = (c.head<2>() - o.robot->head<2>()).norm();
        const double d = xy + std::abs(c.z() - o.robot->z());  // a token on another: the upper one
        if (xy <= 0.05 && d < best) best = d, truth = name;
      }
    }
    p.truth.push_back(truth);
  }
  return p;
}

std::size_t SceneTeaching::taught() const {
  return std::size_t(std::count_if(objects.begin(), objects.end(), [](const Object& o) { return o.push != 0; }));
}

SceneTeaching teach_scene(sim::SimWorld& world, const std::filesystem::path& db, const grounding::Provenance& provenance) {
  vision::ImageSegmenter segmenter(sim::tabletop_segmentation(world.scene().world));
  const Perception seen = perceive(world, segmenter);
  if (seen.seg.objects.empty()) throw InputError("teach scene: the camera sees no object in the scene");
  grounding::Store store(db);
  const sim::TabletopScene& scene = world.scene();
  const auto named = scene.objects();
  const std::vector<std::string> names = vision::object_feature_subset(store.cloud().schema());
  store.ensure_schema(vision::object_feature_schema(scene.image_width, scene.image_height).select(names));
  SceneTeaching out;
  for (std::size_t i = 0; i < seen.seg.objects.size(); ++i) {
    SceneTeaching::Object o;
    o.position = *seen.seg.objects[i].robot;
    if (!seen.truth[i].empty()) {
      o.name = seen.truth[i];
      const auto it = std::find_if(named.begin(), named.end(), [&](const auto& n) { return n.name == o.name; });
      assert(it != named.end() && "perceive() names only the scene's objects");
      o.words = it->words;
      if (vision::has_features(seen.seg, i, names))  // else seen without depth: its size is unknown
        o.push = store.push(o.words, vision::object_features(seen.seg, i, names), provenance);
    }
    out.objects.push_back(std::move(o));
  }
  return out;
}

SimRobot::SimRobot(sim::SimWorld& world, grounding::Store& store, inference::Predictor& predictor, SimRobotParams params)
    : world_(&world), store_(&store), cloud_(&store.cloud()), predictor_(&predictor), params_(std::move(params)),
      segmenter_([&] {
        params_.validate();
        return params_.segmentation.value_or(sim::tabletop_segmentation(world.scene().world));
      }()) {
  store.ensure_schema(wanted_schema());
}

SimRobot::SimRobot(sim::SimWorld& world, const grounding::SemanticPointCloud& knowledge, inference::Predictor& predictor,
                   SimRobotParams params)
    : world_(&world), cloud_(&knowledge), predictor_(&predictor), params_(std::move(params)), segmenter_([&] {
        params_.validate();
        return params_.segmentation.value_or(sim::tabletop_segmentation(world.scene().world));
      }()) {
  check_schema("the knowledge given");
}

features::FeatureSchema SimRobot::wanted_schema() const {
  const auto& scene = world_->scene();
  return vision::object_feature_schema(scene.image_width, scene.image_height).select(params_.features);
}

void SimRobot::check_schema(const std::string& where) const {
  const auto& scene = world_->scene();
  if (cloud_->schema() == wanted_schema()) return;
  std::vector<std::string> have;
  for (const auto& d : cloud_->schema().defs()) have.push_back(d.name);
  throw InputError(fmt::format("sim robot: '{}' holds the features {} but the robot grounds on {} of a {}x{} camera; "
                               "use another store",
                               where, fmt::join(have, ", "), fmt::join(params_.features, ", "), scene.image_width,
                               scene.image_height));
}

void SimRobot::set_world(sim::SimWorld& world) {
  if (world.scene().image_width != world_->scene().image_width || world.scene().image_height != world_->scene().image_height)
    throw InputError(fmt::format("sim robot: the new world's camera is {}x{}, the robot's {}x{}", world.scene().image_width,
                                 world.scene().image_height, world_->scene().image_width, world_->scene().image_height));
  world_ = &world;
  last_touch_.clear();
}

dialogue::Outcome SimRobot::teach(const std::vector<std::string>& words) {
  if (!store_) return {false, "I cannot learn in this session: my knowledge is read-only"};
  const Perception seen = perceive(*world_, segmenter_);
  if (!seen.seg.gaze) return {false, "I see nothing to name"};
  if (!vision::has_features(seen.seg, *seen.seg.gaze, params_.features))
    return {false, "I could not learn that: I see it without its depth, so I cannot tell its size"};
  try {
    store_->push(words, vision::object_features(seen.seg, *seen.seg.gaze, params_.features),
                 {"ris robot: this is", "", ""});
  } catch (const InputError& e) {  // the store refused the teaching (nothing was committed)
    return {false, fmt::format("I could not learn that: {}", e.what())};
  } catch (const StoreError& e) {
    return {false, fmt::format("I could not learn that: {}", e.what())};
  }
  return {true, fmt::format("I learned: {}", join_words(words))};
}

std::optional<dialogue::Outcome> SimRobot::touch_rank(TouchAttempt& a, std::size_t rank) {
  a.rank = rank;
  a.touch = {};
  a.touched.clear();
  a.executed = true;
  if (rank >= a.ranking.matches.size())
    return dialogue::Outcome{false, fmt::format("I see no other object for '{}'", join_words(a.words))};
  const auto& object = a.perception.seg.objects[a.ranking.matches[rank].index];
  try {
    a.touch = world_->touch(*object.robot, params_.touch);
    world_->move_to(world_->home());
  } catch (const InputError& e) {  // the arm refused the motion, or the simulation went unstable: said, not fatal
    return dialogue::Outcome{false, fmt::format("my arm failed: {}", e.what())};
  } catch (const sim::SimulationError& e) {
    return dialogue::Outcome{false, fmt::format("my arm failed: {}", e.what())};
  }
  // Only what the fingertip met is touched; a bump of the forearm or a block on the way is not.
  if (a.touch.status == sim::ActionStatus::done && a.touch.contact) a.touched = a.touch.contact->geom;
  if (a.touch.status != sim::ActionStatus::done)
    return dialogue::Outcome{false, fmt::format("I could not touch it ({}): {}", sim::to_string(a.touch.status),
                                                a.touch.message)};
  return std::nullopt;
}

std::vector<std::string> SimRobot::recognition_features() const {
  return params_.recognition_features.empty() ? params_.features : params_.recognition_features;
}

const grounding::SemanticPointCloud& SimRobot::recognition_knowledge() {
  if (params_.recognition_features.empty() || params_.recognition_features == params_.features) return *cloud_;
  if (!recognition_cloud_ || recognition_revision_ != cloud_->revision()) {
    recognition_cloud_ = project(*cloud_, params_.recognition_features);
    recognition_revision_ = cloud_->revision();
  }
  return *recognition_cloud_;
}

dialogue::Outcome SimRobot::touch(const std::vector<std::vector<std::string>>& descriptions) {
  last_touch_.clear();
  last_act_ = ActRecord{};
  if (cloud_->empty()) return {false, "I know no words yet: show me something first (this is a ...)"};
  const Perception seen = perceive(*world_, segmenter_);
  looked_ = seen;
  // Candidates: the objects seen with a position to touch and every feature measured (an object without depth
  // is left out, not fatal).
  const std::vector<std::string> features = recognition_features();
  std::vector<std::size_t> seen_index;
  const std::vector<features::SceneObject> candidates = vision::scene_objects(seen.seg, features, true, &seen_index);
  if (candidates.empty()) return {false, "I see nothing to touch"};
  const grounding::SemanticPointCloud& knowledge = recognition_knowledge();
  std::vector<TouchAttempt> attempts;
  for (const auto& words : descriptions) {
    TouchAttempt a;
    a.words = words;
    try {
      a.prediction = predictor_->predict(knowledge, words);
      a.ranking = inference::recognize(a.prediction, knowledge.schema(), candidates, params_.metric);
    } catch (const InputError& e) {
      return {false, e.what()};
    }
    for (auto& m : a.ranking.matches) m.index = seen_index[m.index];  // into perception.seg.objects
    a.perception = seen;
    attempts.push_back(std::move(a));
  }
  // Every description is kept, touched or not, so a second presentation can try the ones never reached.
  last_touch_ = std::move(attempts);
  std::vector<std::string> done;
  for (auto& a : last_touch_) {
    if (const auto failed = touch_rank(a, 0)) return *failed;
    done.push_back(a.touched);
  }
  return {true, fmt::format("I touched {}", fmt::join(done, " and "))};
}

dialogue::Outcome SimRobot::touch_next(std::size_t i) {
  if (i >= last_touch_.size())
    throw InputError(fmt::format("sim robot: touch_next({}) after a touch of {} descriptions", i, last_touch_.size()));
  TouchAttempt& a = last_touch_[i];
  if (const auto failed = touch_rank(a, a.executed ? a.rank + 1 : 0)) return *failed;
  return {true, fmt::format("I touched {}", a.touched)};
}

std::optional<sim::DrawingSheet> free_sheet(const Perception& seen, const sim::DrawingSheet& wanted,
                                            const sim::TabletopScene& scene, double margin_m) {
  const Eigen::Vector2d base(0.0, scene.arm_base_y);
  auto free = [&](const sim::DrawingSheet& s) {
    const double hx = s.width_m / 2, hy = s.height_m / 2;
    if (std::abs(s.centre_x) + hx > scene.table_half_x || std::abs(s.centre_y) + hy > scene.table_half_y) return false;
    // The farthest point of the sheet from the base is a corner; the nearest may lie on an edge.
    for (const double cx : {-hx, hx})
      for (const double cy : {-hy, hy})
        if ((Eigen::Vector2d(s.centre_x + cx, s.centre_y + cy) - base).norm() > sim::kArmReachMax_m) return false;
    const Eigen::Vector2d nearest(std::clamp(base.x(), s.centre_x - hx, s.centre_x + hx),
                                  std::clamp(base.y(), s.centre_y - hy, s.centre_y + hy));
    if ((nearest - base).norm() < sim::kArmReachMin_m) return false;
    for (const auto& o : seen.seg.objects) {
      if (!o.robot) continue;
      // The object's extent: a disc of its measured area (a square's half diagonal is 25 % more).
      const double r = o.metric_area_m2 ? 0.8 * std::sqrt(*o.metric_area_m2) : 0.05;
      const double dx = std::max(0.0, std::abs(o.robot->x() - s.centre_x) - hx);
      const double dy = std::max(0.0, std::abs(o.robot->y() - s.centre_y) - hy);
      if (std::hypot(dx, dy) < r + margin_m) return false;
    }
    return true;
  };
  if (free(wanted)) return wanted;
  std::optional<sim::DrawingSheet> best;
  double best_d = INFINITY;
  for (double x = -scene.table_half_x; x <= scene.table_half_x; x += 0.01)
    for (double y = -scene.table_half_y; y <= scene.table_half_y; y += 0.01) {
      sim::DrawingSheet s = wanted;
      s.centre_x = x, s.centre_y = y;
      const double d = std::hypot(x - wanted.centre_x, y - wanted.centre_y);
      if (d < best_d && free(s)) best = s, best_d = d;
    }
  return best;
}

dialogue::Outcome SimRobot::imagine(const std::vector<std::string>& words) {
  last_drawing_.reset();
  last_mental_.reset();
  if (cloud_->empty()) return {false, "I know no words yet: show me something first (this is a ...)"};
  inference::Prediction p;
  try {
    p = predictor_->predict(*cloud_, words);
  } catch (const InputError& e) {
    return {false, e.what()};
  }
  std::string stem = "imagined";
  for (const auto& w : words) stem += "_" + w;
  const auto path = [&](const char* suffix) { return (params_.image_dir / (stem + suffix)).string(); };
  // Writes what there is to show; says where, or why not.
  const auto show = [&](const std::vector<std::pair<const char*, const cv::Mat*>>& images) -> std::string {
    if (params_.image_dir.empty()) return "";
    try {
      std::filesystem::create_directories(params_.image_dir);
      for (const auto& [suffix, image] : images) vision::write_image(path(suffix), *image);
      return fmt::format("; see {}", path(".png"));
    } catch (const std::exception& e) {
      return fmt::format("; the images could not be written: {}", e.what());
    }
  };
  try {
    const auto policy = reconstruction::CanvasPolicy::robot(params_.drawing.sheet.width_m,
                                                            params_.drawing.sheet.height_m, params_.canvas_px_per_m);
    last_mental_ = reconstruction::imagine(*cloud_, p, policy, params_.imagination).result;
  } catch (const InputError& e) {
    return {false, fmt::format("I cannot imagine '{}': {}", join_words(words), e.what())};
  }
  if (last_mental_->points.size() < 3) return {false, fmt::format("I cannot imagine '{}'", join_words(words))};
  // The arm could not draw, or the simulation failed: said, and the arm goes home.
  const auto not_drawn = [&](const std::exception& e) -> dialogue::Outcome {
    try {
      world_->move_to(world_->home());
    } catch (const InputError&) {
    } catch (const sim::SimulationError&) {
    }
    return {false, fmt::format("I imagined {} but could not draw it: {}{}", join_words(words), e.what(),
                               show({{".png", &last_mental_->image}}))};
  };
  try {
    ArmDrawingParams drawing = params_.drawing;
    const auto sheet = free_sheet(perceive(*world_, segmenter_), drawing.sheet, world_->scene());
    if (!sheet)
      return {false, fmt::format("I imagined {} but the table has no free space to draw it{}", join_words(words),
                                 show({{".png", &last_mental_->image}}))};
    drawing.sheet = *sheet;
    last_drawing_ = draw_mental_model(*world_, *last_mental_, drawing);
  } catch (const InputError& e) {
    return not_drawn(e);
  } catch (const sim::SimulationError& e) {
    return not_drawn(e);
  }
  const std::string where = show({{".png", &last_drawing_->mental.image},
                                  {"_drawing.png", &last_drawing_->capture},
                                  {"_camera.png", &last_drawing_->camera}});
  return {true, fmt::format("I imagined {} and drew it ({:.1f} s of drawing){}", join_words(words),
                            last_drawing_->drawn.duration_s, where)};
}

}  // namespace ris::robot
