#include "ris/execution/execution.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <pagmo/population.hpp>
#include <random>
#include <limits>
#include <mutex>

#include "ris/core/error.h"
#include "ris/core/seed.h"
#include "ris/sim/hand_eye.h"
#include "ris/vision/box_sight.h"
#include "ris/vision/frame_recorder.h"
#include "ris/vision/image_segmentation.h"

namespace ris::execution {

Sensor parse_sensor(const std::string& name) { return kSensors.parse(name, "sensor"); }
std::string to_string(Sensor s) { return kSensors.name(s); }
Handling parse_handling(const std::string& name) { return kHandlings.parse(name, "handling"); }
std::string to_string(Handling h) { return kHandlings.name(h); }

void RolloutParams::validate() const {
  if (joints.empty()) throw InputError("rollout: no joints to evolve");
  if (steps < 2 || steps > 100) throw InputError(fmt::format("rollout: steps = {} must be in 2..100", steps));
  if (samples < 4 || samples > 1000) throw InputError(fmt::format("rollout: samples = {} must be in 4..1000", samples));
  if (!(timestep_s >= 0.0005 && timestep_s <= 0.01))
    throw InputError(fmt::format("rollout: timestep_s = {} must be in [0.0005, 0.01]", timestep_s));
  if (camera_width < 64 || camera_width > 1280)
    throw InputError(fmt::format("rollout: camera_width = {} must be in 64..1280 px", camera_width));
}

void watch_actions_from_persons_side(sim::TabletopScene& scene) {
  scene.camera_height = 0.80;
  scene.camera_y = 0.45;
  scene.camera_tilt_deg = 29.0;
}

sim::TabletopScene execution_scene(const sim::Box& object, double timestep_s, bool contacts, Handling handling) {
  sim::TabletopScene s;
  watch_actions_from_persons_side(s);
  s.timestep_s = timestep_s;
  if (handling == Handling::welded) {
    s.held = object;
    s.contacts = contacts;
  } else {
    sim::Box box = object;
    box.movable = true;
    box.carried = false;
    s.boxes.push_back(box);
    s.contacts = true;  // the box rests on the table
  }
  s.validate();
  return s;
}

namespace {

// The object seen by the camera: the largest region of its colour (any saturated hue band around it).
vision::SegmentationParams object_segmentation(const std::string& color) {
  vision::SegmentationParams p;
  p.method = vision::SegmentationMethod::hsv_hue;
  const std::pair<double, double> band = color == "green" ? std::pair{90.0, 150.0}
                                         : color == "blue" ? std::pair{200.0, 260.0}
                                         : color == "yellow" ? std::pair{40.0, 70.0}
                                                              : std::pair{340.0, 20.0};  // red
  p.hsv = {band.first, band.second, vision::Band::pass, 80, 40};
  p.kernel_percent = 0;
  p.min_area_px = 8;
  p.max_objects = 1;
  return p;
}

// The camera as the robot believes it (`believed`), at the image size `scene` renders.
vision::CameraModel camera_model(const sim::CameraCalibration& believed, const sim::TabletopScene& scene) {
  vision::CameraModel camera;
  camera.intrinsics = believed.intrinsics;
  camera.robot_from_camera = believed.robot_from_camera;
  camera.image = {scene.image_width, scene.image_height};
  return camera;
}
}  // namespace

// A world with the arm holding the object, and the segmenter that finds the object in its camera's frames.
struct Rollout::Worker {
  std::unique_ptr<sim::SimWorld> world;
  std::unique_ptr<vision::ImageSegmenter> segmenter;
};

// The idle workers of one Rollout and its copies. A rollout takes one (or makes one when all are busy) and gives
// it back when done.
struct Rollout::Pool {
  std::mutex mutex;
  std::vector<std::unique_ptr<Worker>> idle;
  std::size_t made = 0;
};

Rollout::Rollout(sim::Box object, RolloutParams params, double duration_s, Eigen::VectorXd fixed,
                 std::optional<sim::CameraCalibration> calibration)
    : object_(std::move(object)),
      params_(std::move(params)),
      calibration_(std::move(calibration)),
      duration_s_(duration_s),
      fixed_(std::move(fixed)),
      count_(std::make_shared<std::atomic<unsigned long long>>(0)),
      pool_(std::make_shared<Pool>()) {
  params_.validate();
  if (object_.color != "green" && object_.color != "blue" && object_.color != "yellow" && object_.color != "red")
    throw InputError("rollout: the held object's colour must be green, blue, yellow or red (the camera finds it by hue), got '" +
                     object_.color + "'");
  if (!(duration_s_ > 0.1 && duration_s_ < 120.0))
    throw InputError(fmt::format("rollout: duration {} s must be in (0.1, 120)", duration_s_));
  std::unique_ptr<Worker> first = make_worker();
  if (fixed_.size() != Eigen::Index(first->world->arm().dof()))
    throw InputError(fmt::format("rollout: {} fixed angles for an arm of {} joints", fixed_.size(), first->world->arm().dof()));
  pool_->idle.push_back(std::move(first));
  pool_->made = 1;
  static const std::vector<std::string> names = {"j1", "j2", "j3", "j4", "j5"};
  for (const auto& j : params_.joints) {
    const auto it = std::find(names.begin(), names.end(), j);
    if (it == names.end()) throw InputError("rollout: unknown joint '" + j + "'; the arm has j1..j5");
    joint_index_.push_back(int(it - names.begin()));
  }
}

std::unique_ptr<Rollout::Worker> Rollout::make_worker() const {
  sim::TabletopScene scene = execution_scene(object_, params_.timestep_s, params_.contacts, params_.handling);
  scene.world = params_.world;
  scene.imperfections.seed = params_.world_seed;
  if (params_.sensor == Sensor::camera) {
    scene.image_width = params_.camera_width;
    scene.image_height = params_.camera_width * 3 / 4;
  }
  sim::ControlParams control;
  control.settle_timeout_s = 0.0;  // sample the motion itself, not a wait at its end
  auto worker = std::make_unique<Worker>();
  worker->world = std::make_unique<sim::SimWorld>(scene, control);
  if (calibration_) worker->world->set_calibration(*calibration_);
  if (params_.sensor == Sensor::camera)
    worker->segmenter = std::make_unique<vision::ImageSegmenter>(object_segmentation(object_.color));
  return worker;
}

std::size_t Rollout::worlds() const {
  std::lock_guard lock(pool_->mutex);
  return pool_->made;
}

unsigned long long Rollout::count() const { return count_->load(); }

std::vector<Eigen::VectorXd> Rollout::waypoints(const pagmo::vector_double& genome) const {
  if (genome.size() != dimension())
    throw InputError(fmt::format("rollout: a genome of {} values for {} steps × {} joints", genome.size(), params_.steps,
                                 params_.joints.size()));
  std::vector<Eigen::VectorXd> out;
  const std::size_t nj = params_.joints.size();
  for (int s = 0; s < params_.steps; ++s) {
    Eigen::VectorXd q = fixed_;
    for (std::size_t j = 0; j < nj; ++j) q[joint_index_[j]] = genome[std::size_t(s) * nj + j];
    out.push_back(q);
  }
  return out;
}

FeatureTrajectory Rollout::run(const pagmo::vector_double& genome, const std::function<void(const vision::Frame&)>& record,
                               double record_fps, std::string* grip) const {
  std::unique_ptr<Worker> worker;
  {
    std::lock_guard lock(pool_->mutex);
    if (!pool_->idle.empty()) {
      worker = std::move(pool_->idle.back());
      pool_->idle.pop_back();
    } else {
      ++pool_->made;
    }
  }
  if (!worker) worker = make_worker();
  // Back to the pool however the rollout ends.
  struct Return {
    Pool& pool;
    std::unique_ptr<Worker>& worker;
    ~Return() {
      std::lock_guard lock(pool.mutex);
      pool.idle.push_back(std::move(worker));
    }
  } give_back{*pool_, worker};
  sim::SimWorld& w = *worker->world;
  std::vector<Eigen::VectorXd> path = waypoints(genome);
  for (auto& q : path) q = q.cwiseMax(w.limits().lower).cwiseMin(w.limits().upper);
  w.reset(path.front());
  // The suction cup starts holding the box (when the posture lets the box hang free of the table, else the box
  // is where the start pushes it); a pushed box rests where the scene put it.
  std::string grip_failure;
  if (params_.handling == Handling::suction && !w.hold_at_fingertip(object_.name, object_.half_z, &grip_failure))
    grip_failure = "the cup could not take the box at the start posture (" + grip_failure + ")";
  const std::vector<double> segment_s(path.size() - 1, duration_s_ / double(path.size() - 1));
  const sim::JointTrajectory traj = sim::plan_through(path, w.limits(), segment_s);
  const std::string site = object_.name + "_centre";
  const auto centre = [&](const sim::SimWorld& s) {
    return params_.handling == Handling::welded ? s.site_position(site) : s.body_position(object_.name);
  };
  FeatureTrajectory out;
  std::vector<Eigen::Vector3d> points;
  vision::ImageSegmenter* segmenter = worker->segmenter.get();
  // Until the camera first sees the box: the point at which it would measure the box where the rollout starts it,
  // through the camera the robot believes in (box_sight.h), or the top face's centre if it has it out of view.
  Eigen::Vector3d last = centre(w);
  if (params_.sensor == Sensor::camera) {
    vision::BoxShape shape;
    shape.robot_from_box.translation() = last;
    shape.half_extents << object_.half_x, object_.half_y, object_.half_z;
    last = vision::seen_point(shape, camera_model(w.calibration(), w.scene()))
               .value_or(last + Eigen::Vector3d(0, 0, object_.half_z));
  }
  const double rate = std::min((params_.samples - 1) / traj.duration(), 1.0 / params_.timestep_s);
  const int id = w.watch(
      [&](sim::SimWorld& s) {
        Eigen::Vector3d p;
        if (params_.sensor == Sensor::ground_truth) {
          p = centre(s);
        } else {
          const vision::Frame& f = s.render();
          const vision::ImageSegmentation seg = segmenter->segment(f);
          p = !seg.objects.empty() && seg.objects[0].robot ? *seg.objects[0].robot : last;  // hidden: hold
        }
        last = p;
        out.times.push_back(s.time_s());
        points.push_back(p);
      },
      rate);
  const int recording = record ? w.record(record, record_fps) : 0;
  try {
    w.execute(traj);
  } catch (...) {
    w.unwatch(id);
    if (recording) w.unwatch(recording);
    throw;
  }
  w.unwatch(id);
  if (recording) w.unwatch(recording);
  if (params_.handling == Handling::suction && grip_failure.empty() && w.holding() != object_.name)
    grip_failure = w.dropped() == object_.name ? "the box slipped off the cup on the way (its load passed the cup's hold)"
                                               : "the cup let go of the box on the way";
  if (grip) *grip = grip_failure;
  ++*count_;
  out.values.resize(Eigen::Index(points.size()), 3);
  for (std::size_t k = 0; k < points.size(); ++k) out.values.row(Eigen::Index(k)) = points[k].transpose();
  return out.rescaled();
}

ExecutionProblem::ExecutionProblem(std::shared_ptr<const Rollout> rollout, FeatureTrajectory target, DtwParams dtw,
                                   pagmo::vector_double lower, pagmo::vector_double upper)
    : rollout_(std::move(rollout)), target_(std::move(target)), dtw_(dtw), lower_(std::move(lower)), upper_(std::move(upper)) {}

pagmo::vector_double ExecutionProblem::fitness(const pagmo::vector_double& x) const {
  return {discrepancy(rollout_->run(x).resampled(int(target_.samples())), target_, dtw_)};
}

void ExecuteParams::validate() const {
  rollout.validate();
  ga.validate();
  if (population < 5 || population > 500) throw InputError(fmt::format("execute: population = {} must be in 5..500", population));
  if (max_evaluations < 2 * population + 1)
    throw InputError(fmt::format("execute: max_evaluations = {} must be at least 2 × population + 1 = {}", max_evaluations,
                                 2 * population + 1));
  if (!(cmaes_sigma0 > 0.0 && cmaes_sigma0 <= 1.0)) throw InputError(fmt::format("execute: cmaes_sigma0 = {} must be in (0, 1]", cmaes_sigma0));
  if (!(search_radius_rad >= 0.0 && search_radius_rad <= 6.3))
    throw InputError(fmt::format("execute: search_radius_rad = {} must be in [0, 6.3]", search_radius_rad));
  if (threads < 0) throw InputError(fmt::format("execute: threads = {} must be >= 0", threads));
  dtw.validate();
}

ExecuteParams ExecuteParams::ik_seeded(evolution::Optimizer o) {
  ExecuteParams p;
  p.optimizer = o;
  p.seed_with_ik = true;
  p.search_radius_rad = 0.5;
  if (o == evolution::Optimizer::cmaes) p.cmaes_sigma0 = 0.01;  // small steps around a seed that is already close
  return p;
}

ExecuteParams ExecuteParams::from_random(evolution::Optimizer o) {
  ExecuteParams p;
  p.optimizer = o;
  p.seed_with_ik = false;
  p.search_radius_rad = 0.0;  // the joint limits
  return p;
}

void record_replay(const ExecuteResult& result, RolloutParams params, double duration_s, const std::filesystem::path& path,
                   double fps) {
  if (result.waypoints.empty()) throw InputError("record: the execution has no winner to replay");
  vision::FrameRecorder recorder(path, fps);
  params.sensor = Sensor::ground_truth;
  params.contacts = true;  // the replay the reported RMS is of
  Rollout(result.object, params, duration_s, result.waypoints.front(), result.calibration)
      .run(result.genome, [&](const vision::Frame& f) { recorder.write(f); }, fps);
}

Eigen::VectorXd rms_difference(const FeatureTrajectory& a, const FeatureTrajectory& b) {
  if (a.samples() != b.samples() || a.features() != b.features())
    throw InputError("rms: the trajectories are not sampled alike");
  return (a.values - b.values).array().square().colwise().mean().sqrt().transpose();
}

nlohmann::json ExecuteResult::to_json() const {
  nlohmann::json log_j = nlohmann::json::array();
  for (const auto& g : log) log_j.push_back({{"generation", g.generation}, {"evaluations", g.evaluations}, {"best", g.best_fitness}, {"seconds", g.seconds}});
  return {{"discrepancy", discrepancy}, {"rms_m", {rms_m.x(), rms_m.y(), rms_m.z()}}, {"evaluations", evaluations},
          {"seconds", seconds}, {"ik_seed_discrepancy", ik_seed_discrepancy}, {"calibration_error_m", calibration_error_m},
          {"ik_seed_rms_m", {ik_seed_rms_m.x(), ik_seed_rms_m.y(), ik_seed_rms_m.z()}}, {"genome", genome},
          {"contact_replay_difference_m", contact_replay_difference_m}, {"grip", grip}, {"ik_seed_grip", ik_seed_grip},
          {"executed", executed.to_json()}, {"target", target.to_json()}, {"log", log_j}};
}

namespace {
// The finger's capsule radius [m] (tabletop_scene.cpp's last link) and the gap a push starts with [m].
constexpr double kFingerRadius_m = 0.008, kPushGap_m = 0.002;
// How far above the table a held box is carried at its lowest [m].
constexpr double kCarryClearance_m = 0.004;
}  // namespace

ExecuteResult execute_action(const Generalization& action, const sim::Box& object, const ExecuteParams& params,
                             const std::function<void(const evolution::GenerationLog&)>& progress) {
  params.validate();
  if (action.features() != 3) throw InputError(fmt::format("execute: the action has {} features; execution reproduces x, y, z", action.features()));
  const auto start_time = std::chrono::steady_clock::now();
  ExecuteResult r;
  const RolloutParams& rp = params.rollout;
  r.target = action.sample(rp.samples);
  r.object = object;
  // The planner's world: the arm's kinematics (the box in it is where the action starts, as the sensor said).
  r.object.x = action(0.0).x();
  r.object.y = action(0.0).y();
  sim::SimWorld planner(execution_scene(r.object, rp.timestep_s, true, rp.handling));
  // The realistic robot calibrates its camera and encoders first (hand-eye, at the camera's full size).
  if (rp.world == sim::WorldKind::realistic) {
    sim::TabletopScene full = execution_scene(r.object, rp.timestep_s, true, rp.handling);
    full.world = rp.world;
    full.imperfections.seed = rp.world_seed;
    const sim::HandEyeResult he = sim::calibrate_hand_eye(full);
    r.calibration = he.calibration;
    r.calibration_error_m = he.translation_error_m;
  }
  // The point the sensor measures is the box's centre (ground truth) or, for the camera, the point its view of
  // the box gives (box_sight.h), which the robot models with the camera it believes in.
  const vision::CameraModel camera = camera_model(r.calibration ? *r.calibration : planner.calibration(), planner.scene());
  const double rest_z = planner.scene().table_height + object.half_z;
  const auto centre_measured_at = [&](const Eigen::Vector3d& seen, std::optional<double> rest) -> Eigen::Vector3d {
    if (rp.sensor == Sensor::ground_truth) return rest ? Eigen::Vector3d(seen.x(), seen.y(), *rest) : seen;
    vision::BoxShape shape;
    shape.robot_from_box.translation() = Eigen::Vector3d(seen.x(), seen.y(), rest ? *rest : seen.z());
    shape.half_extents << object.half_x, object.half_y, object.half_z;
    const std::optional<Eigen::Vector3d> c = vision::centre_seen_at(seen, shape, camera, rest);
    if (!c)
      throw InputError(fmt::format("execute: the camera cannot see a box measured at ({:.3f}, {:.3f}, {:.3f}) m", seen.x(),
                                   seen.y(), seen.z()));
    return *c;
  };
  // A free box rests where the action starts.
  const Eigen::Vector3d start_centre = centre_measured_at(action(0.0), rest_z);
  r.object.x = start_centre.x();
  r.object.y = start_centre.y();
  // Where the fingertip is relative to the box's centre: on its top face when holding it; when pushing, behind
  // it (the side away from where the push goes), at half its height.
  Eigen::Vector3d tip_from_centre(0, 0, object.half_z);
  if (rp.handling == Handling::pushed && params.ik_start == IkStart::contact) {
    const Eigen::Vector2d along = (action(1.0) - action(0.0)).head<2>();
    if (along.norm() < 0.01)
      throw InputError(fmt::format("execute: a push whose box moves {:.1f} mm on the table has no direction to push in "
                                   "(at least 10 mm)",
                                   1000 * along.norm()));
    const Eigen::Vector2d d = along.normalized();
    // The box's face it is pushed on: its half extent along the push (the box is axis-aligned at yaw 0).
    const double half = std::abs(d.x()) * object.half_x + std::abs(d.y()) * object.half_y;
    tip_from_centre << -d * (half + kFingerRadius_m + kPushGap_m), 0.0;
  }
  // The inverse-kinematics seed: the fingertip at each time step, the finger pointing down; the joints that do
  // not evolve keep the first step's angles, and the others are solved again with those held.
  // A held box the action moves along the table is carried just clear of it: dragged, its friction would pull
  // it off the cup.
  const double lowest_centre_z = rest_z + kCarryClearance_m;
  const auto box_at = [&](double s) {
    if (rp.handling == Handling::pushed) return centre_measured_at(action(s), rest_z);
    Eigen::Vector3d c = centre_measured_at(action(s), std::nullopt);
    if (rp.handling == Handling::suction) c.z() = std::max(c.z(), lowest_centre_z);
    return c;
  };
  std::string why;
  const auto first =
      planner.inverse_kinematics({box_at(0.0) + tip_from_centre, Eigen::Vector3d(0, 0, -1)}, &why);
  if (!first) throw InputError("execute: the action starts where the arm cannot reach the object: " + why);
  Eigen::VectorXd fixed = *first;
  // The rollouts' camera reads out at camera_width.
  const std::optional<sim::CameraCalibration> seen_by =
      r.calibration && rp.sensor == Sensor::camera
          ? std::optional(r.calibration->at_scale(double(rp.camera_width) / sim::TabletopScene{}.image_width))
          : r.calibration;
  auto rollout = std::make_shared<Rollout>(r.object, rp, action.mean_duration_s(), fixed, seen_by);
  const bool welded = rp.handling == Handling::welded;
  // What the IK of each step aims at: the box's centre (held: where it hangs from the finger, whatever the
  // finger's pitch), or, pushing, the fingertip behind it.
  const bool pushed = rp.handling == Handling::pushed;
  sim::Arm moving(planner.model(), rp.joints,
                  welded ? object.name + "_centre" : pushed ? std::string("tip") : "hold_" + object.name);
  const Eigen::Vector3d site_from_centre = pushed ? tip_from_centre : Eigen::Vector3d::Zero();
  std::vector<std::pair<std::string, double>> others;
  for (int j = 0; j < 5; ++j)
    if (std::find(rollout->joint_indices().begin(), rollout->joint_indices().end(), j) == rollout->joint_indices().end())
      others.emplace_back(fmt::format("j{}", j + 1), fixed[j]);
  moving.hold(planner.model(), others);
  pagmo::vector_double seed;
  Eigen::VectorXd q(Eigen::Index(rp.joints.size()));
  for (std::size_t j = 0; j < rp.joints.size(); ++j) q[Eigen::Index(j)] = fixed[rollout->joint_indices()[j]];
  for (int s = 0; s < rp.steps; ++s) {
    const sim::IkResult ik =
        moving.solve(planner.model(), box_at(double(s) / (rp.steps - 1)) + site_from_centre, q);
    q = ik.q;  // the closest posture even when not converged: the evolution corrects it
    seed.insert(seed.end(), q.begin(), q.end());
  }
  // Bounds: the joint limits, or a box around the seed.
  pagmo::vector_double lo(seed.size()), hi(seed.size());
  for (std::size_t i = 0; i < seed.size(); ++i) {
    const int joint = rollout->joint_indices()[i % rp.joints.size()];
    const double l = planner.limits().lower[joint], u = planner.limits().upper[joint];
    lo[i] = params.search_radius_rad > 0 ? std::max(l, seed[i] - params.search_radius_rad) : l;
    hi[i] = params.search_radius_rad > 0 ? std::min(u, seed[i] + params.search_radius_rad) : u;
  }
  pagmo::problem prob{ExecutionProblem(rollout, r.target, params.dtw, lo, hi)};
  r.ik_seed_discrepancy = prob.fitness(seed)[0];
  {
    RolloutParams physical = rp;
    physical.contacts = true;
    r.ik_seed_executed = Rollout(r.object, physical, action.mean_duration_s(), fixed, seen_by)
                             .run(seed, {}, 20.0, &r.ik_seed_grip)
                             .resampled(rp.samples);
    r.ik_seed_rms_m = rms_difference(r.ik_seed_executed, r.target);
  }
  // The population: around the seed (ris) or uniformly random in the bounds (the thesis).
  pagmo::population pop{prob};
  std::mt19937_64 rng(derive_seed(params.seed, "population"));
  for (int i = 0; i < params.population; ++i) {
    pagmo::vector_double x(seed.size());
    for (std::size_t g = 0; g < x.size(); ++g) {
      if (params.seed_with_ik) {
        x[g] = i == 0 ? seed[g] : std::clamp(seed[g] + std::normal_distribution<double>(0, 0.05 * (hi[g] - lo[g]))(rng), lo[g], hi[g]);
      } else {
        x[g] = std::uniform_real_distribution<double>(lo[g], hi[g])(rng);
      }
    }
    pop.push_back(x);
  }
  evolution::EvolveParams ep;
  ep.optimizer = params.optimizer;
  ep.ga = params.ga;
  ep.cmaes_sigma0 = params.cmaes_sigma0;
  ep.cmaes_max_generations = std::numeric_limits<int>::max();  // the evaluation budget bounds the search
  ep.max_evaluations = static_cast<unsigned long long>(params.max_evaluations);
  ep.threads = params.threads;
  ep.seed = params.seed;
  evolution::Evolution e = evolution::evolve(std::move(pop), ep, progress);
  pop = std::move(e.population);
  r.log = std::move(e.log);
  r.genome = pop.champion_x();
  r.discrepancy = pop.champion_f()[0];
  r.evaluations = pop.get_problem().get_fevals();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  r.waypoints = rollout->waypoints(r.genome);
  // The winner replayed with contact dynamics on (what the robot would really do).
  RolloutParams physical = rp;
  physical.contacts = true;
  r.executed = Rollout(r.object, physical, action.mean_duration_s(), fixed, seen_by)
                   .run(r.genome, {}, 20.0, &r.grip)
                   .resampled(rp.samples);
  if (welded && !rp.contacts)
    r.contact_replay_difference_m = rms_difference(r.executed, rollout->run(r.genome).resampled(rp.samples)).maxCoeff();
  r.rms_m = rms_difference(r.executed, r.target);
  return r;
}

}  // namespace ris::execution
