// Execution (thesis 6.1.3): joint trajectories that reproduce an action's effects on an object, found by
// evolution. The genome is k time steps × the joints used, as joint positions; each candidate is executed in
// the simulated world by the arm holding the object, the object's feature trajectory is measured (by the
// simulator's ground truth, or by the simulated camera through the vision component), and its discrepancy d
// to the generalized action (Eq. 6.9) is the fitness.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>

#include "ris/core/config.h"
#include "ris/execution/dtw.h"
#include "ris/execution/generalization.h"
#include "ris/evolution/evolve.h"
#include "ris/sim/world.h"

namespace ris::execution {

enum class Sensor {
  ground_truth,  ///< The held object's centre from the simulator (fast).
  camera,        ///< The simulated RGB-D camera: the object segmented by colour, its centroid in the robot frame.
};
inline constexpr auto kSensors =
    config::enum_table<Sensor>({{"ground-truth", Sensor::ground_truth}, {"camera", Sensor::camera}});
Sensor parse_sensor(const std::string& name);  ///< "ground-truth" or "camera"; throws InputError otherwise.
std::string to_string(Sensor s);

/// How the arm moves the object.
enum class Handling {
  /// The suction cup holds a free box from the start (the box is put on the fingertip, as a person hands it over):
  /// it collides with the table and slips off when the load passes the cup's force (GripperParams).
  suction,
  /// A free box resting on the table where the action starts; only the finger pushing it moves it.
  pushed,
  /// The simulator's shortcut of earlier versions: the box is a body of the finger, so it cannot slip, and it
  /// collides with nothing unless `contacts`.
  welded,
};
inline constexpr auto kHandlings = config::enum_table<Handling>(
    {{"suction", Handling::suction}, {"pushed", Handling::pushed}, {"welded", Handling::welded}});
Handling parse_handling(const std::string& name);  ///< "suction", "pushed" or "welded"; throws InputError otherwise.
std::string to_string(Handling h);

struct RolloutParams {
  std::vector<std::string> joints = {"j1", "j2", "j3"};  ///< The joints that evolve; the others stay put.
  int steps = 10;                ///< k: time steps of the genome (thesis: 10).
  int samples = 40;              ///< Object samples per rollout, compared at this many points.
  Sensor sensor = Sensor::ground_truth;
  Handling handling = Handling::suction;
  /// The world rollouts run in. The realistic one has the realistic camera and the calibration errors drawn from
  /// `world_seed` (sim/imperfections.h); execute_action calibrates the robot first, as a robot starting up would.
  sim::WorldKind world = sim::WorldKind::ideal;
  std::uint64_t world_seed = 1;
  double timestep_s = 0.008;     ///< Physics step of rollouts [s] (125 Hz servo updates: stable for this arm).
  int camera_width = 160;        ///< The camera sensor renders at this size [px] (4:3).
  /// Contact dynamics in welded rollouts. Off by default (2.5× faster): the held box collides with nothing, and
  /// execute_action replays the winner with contacts on and reports any difference. A free box (suction,
  /// pushed) always has them: it rests on the table by contact.
  bool contacts = false;
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("joints", joints)("steps", steps)("samples", samples)("sensor", sensor, kSensors)("handling", handling, kHandlings)(
        "world", world, sim::kWorldKinds)("world_seed", world_seed)("timestep_s", timestep_s)("camera_width", camera_width)(
        "contacts", contacts);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static RolloutParams from_json(const nlohmann::json& j, const std::string& path = "rollout") {
    return config::from_json<RolloutParams>(j, path);
  }
};

/// The camera that watches actions, demonstrations and rollouts alike: on the person's side of the table,
/// camera_y 0.45 m and 0.8 m above it, turned 29° back toward the arm so that it looks at the table's centre.
/// From overhead the forearm, reaching from the arm's side, hides a box in the hand most of the time.
void watch_actions_from_persons_side(sim::TabletopScene& scene);

/// The simulated world an action is executed in: the tabletop with the arm and `object` (a box): a body of the
/// finger when welded, else a free box resting at its x, y (contacts on).
sim::TabletopScene execution_scene(const sim::Box& object, double timestep_s, bool contacts = true,
                                   Handling handling = Handling::welded);

/// Executes joint-trajectory genomes for one target action. Thread-safe: each rollout leases a world (and its
/// camera and segmenter) from the Rollout's own pool, so concurrent rollouts never share one, at most as many
/// worlds exist as rollouts ever ran at once, and every world is destroyed with the last copy of the Rollout
/// rather than by whichever thread last used it when that thread ends (at process exit, for TBB's workers).
class Rollout {
 public:
  /// `object` is moved by the arm as params.handling says (a free box rests at its x, y at the start);
  /// `duration_s` is the action's duration; `fixed` the angles [rad] of every arm joint (the evolving ones are
  /// overwritten by the genome). In the realistic world the rollouts' robot believes `calibration` (at the
  /// rollout camera's image size; none: the nominal values).
  Rollout(sim::Box object, RolloutParams params, double duration_s, Eigen::VectorXd fixed,
          std::optional<sim::CameraCalibration> calibration = std::nullopt);
  /// The object's features (x, y, z of its centre [m], or of its top face with the camera) over the execution of
  /// `genome` (k × joints, time-major: the joints of step 0, then step 1, ...), time rescaled to [0, 1]. With
  /// `record`, frames of the main camera go there `record_fps` times per simulated second as the arm moves.
  /// With `grip` and the suction cup: "" when the cup held the box from start to end, else what went wrong (it
  /// could not take the box at the start posture, and why; or the box slipped off on the way).
  FeatureTrajectory run(const pagmo::vector_double& genome, const std::function<void(const vision::Frame&)>& record = {},
                        double record_fps = 20.0, std::string* grip = nullptr) const;
  /// The full joint vectors of the genome's time steps.
  std::vector<Eigen::VectorXd> waypoints(const pagmo::vector_double& genome) const;
  const RolloutParams& params() const { return params_; }
  double duration_s() const { return duration_s_; }
  std::size_t dimension() const { return std::size_t(params_.steps) * params_.joints.size(); }
  const std::vector<int>& joint_indices() const { return joint_index_; }
  /// Rollouts run so far (all threads).
  unsigned long long count() const;
  /// Worlds made so far: at most the number of rollouts that ever ran at once.
  std::size_t worlds() const;

 private:
  struct Worker;
  struct Pool;
  std::unique_ptr<Worker> make_worker() const;
  sim::Box object_;
  RolloutParams params_;
  std::optional<sim::CameraCalibration> calibration_;
  double duration_s_;
  Eigen::VectorXd fixed_;
  std::vector<int> joint_index_;
  std::shared_ptr<std::atomic<unsigned long long>> count_;
  std::shared_ptr<Pool> pool_;
};

/// pagmo UDP: minimize d(rollout(genome), target) over joint bounds.
class ExecutionProblem {
 public:
  ExecutionProblem() = default;
  ExecutionProblem(std::shared_ptr<const Rollout> rollout, FeatureTrajectory target, DtwParams dtw,
                   pagmo::vector_double lower, pagmo::vector_double upper);
  pagmo::vector_double fitness(const pagmo::vector_double& x) const;
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const { return {lower_, upper_}; }
  pagmo::thread_safety get_thread_safety() const { return pagmo::thread_safety::constant; }
  std::string get_name() const { return "CGDA execution (thesis 6.1.3)"; }

 private:
  std::shared_ptr<const Rollout> rollout_;
  FeatureTrajectory target_;
  DtwParams dtw_;
  pagmo::vector_double lower_, upper_;
};

/// Where the inverse-kinematics start puts the fingertip along the action.
enum class IkStart {
  /// Where the finger acts on the box: on its top face holding it; pushing, behind it, against the face away from
  /// where the push goes (ris).
  contact,
  /// On the box's path, at its top face's centre, whatever the handling: the inverse kinematics of the effect alone,
  /// which knows nothing of how a finger moves a free box. The same as contact for a held box; for a push the
  /// search has to find the pushing itself.
  path,
};
inline constexpr auto kIkStarts = config::enum_table<IkStart>({{"contact", IkStart::contact}, {"path", IkStart::path}});

struct ExecuteParams {
  RolloutParams rollout;
  evolution::Optimizer optimizer = evolution::Optimizer::cmaes;
  evolution::SteadyStateGAParams ga;  ///< The thesis' GA (tournament 3, mutation 0.7, stall 50).
  int population = 20;                     ///< Individuals of the GA, λ of CMA-ES [count], >= 5.
  int max_evaluations = 3000;              ///< Budget [rollouts], at least 2 × population + 1.
  double cmaes_sigma0 = 0.3;               ///< CMA-ES initial step, a fraction of the bounds' width.
  /// The search box: the joint limits, or (when > 0) this far around the inverse-kinematics seed [rad].
  double search_radius_rad = 0.5;
  /// Start the population at the IK seed (ris' improvement; the thesis starts from random genomes).
  bool seed_with_ik = true;
  IkStart ik_start = IkStart::contact;     ///< Where that seed puts the fingertip.
  int threads = 0;                         ///< Parallel rollouts of the GA: 0 = all cores, n = at most n threads.
                                           ///< CMA-ES evaluates one by one (pagmo's cmaes has no batch evaluator).
  std::uint64_t seed = 1;
  DtwParams dtw;
  void validate() const;

  /// ris' search (`ris action execute`, the waxing experiment's "ours"): the population starts at the
  /// inverse-kinematics seed and the search box is ± 0.5 rad around it (seed_with_ik, search_radius_rad = 0.5).
  /// With CMA-ES the initial step is small, cmaes_sigma0 = 0.01 of that box (~0.01 rad: the seed is already
  /// close); the GA keeps its defaults. Everything else is the default.
  static ExecuteParams ik_seeded(evolution::Optimizer o);
  /// The thesis' search (`ris action execute --from-random`, the waxing experiment's "thesis"): random genomes
  /// over the joint limits (seed_with_ik false, search_radius_rad = 0). Everything else is the default.
  static ExecuteParams from_random(evolution::Optimizer o);

  template <class V>
  void fields(V& v) {
    v("rollout", rollout)("optimizer", optimizer, evolution::kOptimizers)("ga", ga)("population", population)(
        "max_evaluations", max_evaluations)("cmaes_sigma0", cmaes_sigma0)("search_radius_rad", search_radius_rad)(
        "seed_with_ik", seed_with_ik)("ik_start", ik_start, kIkStarts)("threads", threads)("seed", seed)("dtw", dtw);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static ExecuteParams from_json(const nlohmann::json& j, const std::string& path = "execute") {
    return config::from_json<ExecuteParams>(j, path);
  }
};

struct ExecuteResult {
  sim::Box object;                       ///< The box as the rollouts had it (a free box: where it rested).
  pagmo::vector_double genome;           ///< The winner.
  double discrepancy = 0.0;              ///< Its d.
  FeatureTrajectory executed;            ///< The object's trajectory when the winner is replayed with contact
                                         ///< dynamics on (normalized time).
  double contact_replay_difference_m = 0.0;  ///< Largest per-axis RMS between that replay and the rollout as
                                             ///< evolved (0 when the evolution had contacts on) [m].
  FeatureTrajectory target;              ///< The generalized action at the same samples.
  Eigen::Vector3d rms_m{0, 0, 0};        ///< Time-normalized RMS of executed − target per x, y, z [m].
  /// The suction cup in that replay: "" when it held the box throughout (or nothing is held), else what went
  /// wrong (Rollout::run's grip). The IK start's replay in ik_seed_grip.
  std::string grip, ik_seed_grip;
  unsigned long long evaluations = 0;
  double seconds = 0.0;
  std::vector<evolution::GenerationLog> log;  ///< Best d per generation (Figure 6.3).
  std::vector<Eigen::VectorXd> waypoints;          ///< The winner's joint vectors per time step [rad].
  double ik_seed_discrepancy = 0.0;      ///< d of the IK seed itself (when seeded).
  FeatureTrajectory ik_seed_executed;    ///< The object's trajectory under the IK seed (as `executed`).
  Eigen::Vector3d ik_seed_rms_m{0, 0, 0};  ///< Its RMS against the target per x, y, z [m]: what the search adds.
  /// The realistic world: the robot's calibration (at the camera's full image size; rollouts read it out at
  /// camera_width) and its camera position error against the simulator's truth [m].
  std::optional<sim::CameraCalibration> calibration;
  double calibration_error_m = 0.0;
  nlohmann::json to_json() const;
};

/// Evolves a joint trajectory whose execution moves `object` like `action` (features x, y, z [m]). A free box
/// (suction, pushed) starts where the action starts. With the camera, `action` is what the camera measured, not
/// the box's centre: the box is set down, and the IK start aims, at the centre where the robot's camera would
/// measure it so (vision::centre_seen_at, the camera it believes in); params.ik_start says where along the way
/// the fingertip is put (behind a pushed box, or on its path). Throws InputError when the arm cannot
/// reach the start, the camera cannot see a box where the action starts, or a push whose box moves less than
/// 1 cm (no direction to push in).
ExecuteResult execute_action(const Generalization& action, const sim::Box& object, const ExecuteParams& params,
                             const std::function<void(const evolution::GenerationLog&)>& progress = {});

/// Replays `result`'s winner (an execution of an action lasting `duration_s`, rolled out with `params`) with
/// contact dynamics on, recording the main camera `fps` times per simulated second to `path` (a .mp4/.avi video
/// or a folder of PNG frames). Throws InputError when the recording cannot be written.
void record_replay(const ExecuteResult& result, RolloutParams params, double duration_s, const std::filesystem::path& path,
                   double fps = 20.0);

/// Per feature: RMS of a − b over their common samples (both sampled alike).
Eigen::VectorXd rms_difference(const FeatureTrajectory& a, const FeatureTrajectory& b);

}  // namespace ris::execution
