// The whole robot in the simulated world: what the State Machine acts on (dialogue::Robot), built from the
// components in their data-flow order. The camera's frame is segmented (vision), "this is ..." pushes the words
// with the gazed object's features into the knowledge store (grounding), "touch ..." predicts the described
// object's features and ranks what the camera sees against them (inference), then the arm touches the best one
// (sim), and "imagine ..." evolves a mental image from the prediction (reconstruction) that the arm draws on the
// table.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ris/core/config.h"
#include "ris/dialogue/plan.h"
#include "ris/dialogue/state_machine.h"
#include "ris/grounding/store.h"
#include "ris/inference/relation_model.h"
#include "ris/inference/prediction.h"
#include "ris/inference/recognition.h"
#include "ris/reconstruction/reconstruction.h"
#include "ris/robot/arm_drawing.h"
#include "ris/sim/world.h"
#include "ris/vision/image_segmentation.h"

namespace ris::robot {

/// The Token Test's five features (thesis 7.5): size (metric_area, the exact form of its area/distance ratio),
/// rectangularity, and mean hue, saturation and value.
const std::vector<std::string>& thesis_token_features();
/// ris' default grounding: the thesis' five, and aspect ratio, solidity and circularity, so that an imagined
/// object has the described shape (with area and rectangularity alone, a thin sliver is as "rectangular" as a
/// circle, and a lopsided pentagon as a disc). Recognition keeps to the thesis' five: circles and squares have
/// the same aspect ratio and almost the same solidity, so those only add pixel noise to the distances.
const std::vector<std::string>& token_features();

struct SimRobotParams {
  /// What is grounded and recognized on: vision::object_feature_schema() names.
  std::vector<std::string> features = token_features();
  /// What "touch" predicts and recognizes on: a subset of `features` (empty: all of them).
  std::vector<std::string> recognition_features = thesis_token_features();
  /// How the camera's frames are segmented; empty (JSON null): sim::tabletop_segmentation for the world's kind.
  std::optional<vision::SegmentationParams> segmentation;
  inference::Metric metric = inference::Metric::predictor;  ///< Recognition's distance.
  sim::TouchParams touch;
  sim::CarryParams carry;                        ///< Putting objects somewhere, and touching one with another.
  inference::RelationParams relations;           ///< Where "put ... on / next to / ..." puts it.
  /// "slowly": every motion at this fraction of its speed; "quickly": the touch's descent this many times its
  /// usual speed (the moves between are at the joints' limits already).
  double slow_scale = 0.4, quick_descent_scale = 2.0;
  ArmDrawingParams drawing;                      ///< Where "imagine" draws.
  /// The mental image: ris' smooth outline (reconstruction::Outline::spline) by default.
  reconstruction::ReconstructionParams imagination = [] {
    reconstruction::ReconstructionParams p;
    p.outline = reconstruction::Outline::spline;
    return p;
  }();
  /// Canvas of a mental image without image positions: the drawing sheet at this resolution [px/m]; a metric
  /// area becomes pixels at this scale.
  double canvas_px_per_m = 500.0;
  /// When not empty, "imagine" writes imagined_<words>.png (the mental image), _drawing.png (the scan of the
  /// arm's drawing) and _camera.png (the camera's view of the sheet) here.
  std::filesystem::path image_dir;
  /// Throws InputError naming the bad value (an unknown feature, a scale out of 100..5000 px/m).
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("features", features)("recognition_features", recognition_features)("segmentation", segmentation)(
        "metric", metric, inference::kMetrics)("touch", touch)("carry", carry)("relations", relations)(
        "slow_scale", slow_scale)("quick_descent_scale", quick_descent_scale)("drawing", drawing)(
        "imagination", imagination)("canvas_px_per_m", canvas_px_per_m)("image_dir", image_dir);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static SimRobotParams from_json(const nlohmann::json& j, const std::string& path = "robot") {
    return config::from_json<SimRobotParams>(j, path);
  }
};

/// A robot for a store taught from its camera (teach_scene, `ris sim teach`): it grounds on the store's object
/// features and recognizes on the thesis' five when the store holds them (all of its features otherwise).
/// The five are what stays the same from one view to another; the store's pixel features (area in px, bounding
/// box, position) change with the camera's height and the object's place, so recognizing on them confuses a
/// large token seen from far with a small one seen from near. Throws InputError as
/// vision::object_feature_subset does.
SimRobotParams robot_for_store(const features::FeatureSchema& store_schema);

/// What the camera sees, with the simulator's object at each seen object (for reports and scoring only; the
/// robot never uses it to decide).
struct Perception {
  vision::ImageSegmentation seg;
  std::vector<std::string> truth;  ///< Per seen object: the scene object within 5 cm of it, or "".
};
Perception perceive(sim::SimWorld& world, vision::ImageSegmenter& segmenter);

/// What teach_scene taught: per seen object, the scene object's name and words and the push (`push` 0 and
/// `name` "" for an object that matches none of the scene's, which is not taught).
struct SceneTeaching {
  struct Object {
    std::string name;
    std::vector<std::string> words;
    std::int64_t push = 0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< Where the camera saw it [m, robot frame].
  };
  std::vector<Object> objects;
  std::size_t taught() const;
};
/// The examiner who knows the layout: names every object the camera sees in `world` with the words of the scene
/// object there (tokens: colour, size, shape; boxes: colour box; markers: colour ball), one push each into the
/// store at `db` on its object features (vision::object_feature_schema(): the 24 image features and the metric
/// area for a new store, at the camera's image size), each with `provenance`. An object seen without depth is
/// not taught when the store holds the metric area. The store is opened (or created) only once the camera has
/// seen an object. Throws InputError when it sees none, or the store holds other features than a camera has.
SceneTeaching teach_scene(sim::SimWorld& world, const std::filesystem::path& db, const grounding::Provenance& provenance);

/// One description of a touch command, and what was done for it.
struct TouchAttempt {
  std::vector<std::string> words;
  inference::Prediction prediction;
  inference::Ranking ranking;     ///< Over perception.seg.objects.
  Perception perception;
  bool executed = false;          ///< The arm went for it (a failed earlier description stops the rest).
  std::size_t rank = 0;           ///< The rank gone for (0: the best match).
  sim::TouchResult touch;
  std::string touched;            ///< The geom the fingertip met (status done), "" otherwise.
};

/// One step of an order, as done.
struct ActedStep {
  dialogue::Step step;
  /// The simulator's objects at the seen objects the step used (for reports and scoring only): the object, the
  /// one held to touch with, the relation's references.
  std::string object, instrument;
  std::vector<std::string> references;
  std::optional<sim::TouchResult> touch;        ///< touch, touch with
  std::optional<sim::CarryResult> carry;        ///< put
  std::optional<inference::RelationGoal> goal;  ///< put: where it was meant to go
  bool done = false;
};

/// The last order: its plan over what was seen, and each step as done.
struct ActRecord {
  language::Order order;
  dialogue::Plan plan;
  Perception perception;
  std::vector<ActedStep> steps;
};

/// What teach_relation learnt from: the object moved, from where to where, and the references.
struct RelationTeaching {
  std::string relation;
  std::string moved;                          ///< The simulator's object (for reports only).
  features::Placement before, after;
  std::vector<features::Placement> references;
  Eigen::VectorXd features;                   ///< features::relation_features of them.
  std::int64_t push = 0;
};

class SimRobot : public dialogue::Robot {
 public:
  /// The store's schema must be `params.features` of object_feature_schema(); an empty store gets it. Throws
  /// InputError otherwise, naming both.
  SimRobot(sim::SimWorld& world, grounding::Store& store, inference::Predictor& predictor, SimRobotParams params = {});
  /// A robot that knows `knowledge` and cannot learn more ("this is ..." is refused): for answering the same
  /// commands with other predictors or features.
  SimRobot(sim::SimWorld& world, const grounding::SemanticPointCloud& knowledge, inference::Predictor& predictor,
           SimRobotParams params = {});

  SimRobot(const SimRobot&) = delete;
  SimRobot& operator=(const SimRobot&) = delete;

  dialogue::Outcome teach(const std::vector<std::string>& words) override;
  dialogue::Outcome touch(const std::vector<std::vector<std::string>>& descriptions) override;
  dialogue::Outcome imagine(const std::vector<std::string>& words) override;
  /// Perceives, resolves the order's noun phrases (dialogue::plan) and acts: touches (at the manner's speed),
  /// touches with a held object, and puts objects where a relation says (inference::relation_goal, learnt from
  /// the relations taught or the fixed definitions, as params().relations.method says).
  dialogue::Outcome act(const language::Order& order) override;
  /// Learns a relation from the object moved since the robot last looked (look(), or any command): the seen
  /// object now where none was, from the place left empty, relative to the references (resolved by their words
  /// among the others). One push into the relations' store.
  dialogue::Outcome teach_relation(const language::RelationWord& relation,
                                   const std::vector<language::NounPhrase>& references) override;
  /// Looks at the table and remembers it: what teach_relation compares with.
  void look();
  /// Where the relations taught are kept (a store on features::relation_schema(), written on each teaching), or
  /// read-only knowledge of them. Without either, the robot keeps what it is taught in memory.
  void set_relation_store(grounding::Store& store);
  void set_relation_knowledge(const grounding::SemanticPointCloud& relations);
  const grounding::SemanticPointCloud& relations() const { return *relation_cloud_; }
  const ActRecord& last_act() const { return last_act_; }
  const std::optional<RelationTeaching>& last_relation_teaching() const { return last_relation_; }

  /// The examiner's second presentation: touches the next-ranked object for description `i` of the last touch
  /// (its best one if the arm never went for it). Throws InputError when there was no such description.
  dialogue::Outcome touch_next(std::size_t i);

  /// A different world from now on (e.g. the small tokens removed). Its camera must have the same image size.
  void set_world(sim::SimWorld& world);
  void set_predictor(inference::Predictor& predictor) { predictor_ = &predictor; }

  const std::vector<TouchAttempt>& last_touch() const { return last_touch_; }
  /// The last "imagine": the mental image (when one was evolved), and the arm's drawing of it (when drawn).
  const std::optional<reconstruction::Reconstruction>& last_mental() const { return last_mental_; }
  const std::optional<ArmDrawing>& last_drawing() const { return last_drawing_; }
  const grounding::SemanticPointCloud& knowledge() const { return *cloud_; }
  const SimRobotParams& params() const { return params_; }

 private:
  std::optional<dialogue::Outcome> touch_rank(TouchAttempt& a, std::size_t rank);
  // The robot's features of its camera's objects: what its store must hold.
  features::FeatureSchema wanted_schema() const;
  void check_schema(const std::string& where) const;
  /// The knowledge on the recognition features (a cached projection when they are a proper subset).
  const grounding::SemanticPointCloud& recognition_knowledge();
  std::vector<std::string> recognition_features() const;
  sim::SimWorld* world_;
  grounding::Store* store_ = nullptr;  // null: read-only knowledge
  const grounding::SemanticPointCloud* cloud_;
  inference::Predictor* predictor_;
  SimRobotParams params_;
  vision::ImageSegmenter segmenter_;
  std::optional<grounding::SemanticPointCloud> recognition_cloud_;
  std::uint64_t recognition_revision_ = 0;
  std::vector<TouchAttempt> last_touch_;
  // Relations: a store, read-only knowledge, or this robot's own cloud.
  grounding::Store* relation_store_ = nullptr;
  grounding::SemanticPointCloud own_relations_{features::relation_schema()};
  const grounding::SemanticPointCloud* relation_cloud_ = &own_relations_;
  bool relations_read_only_ = false;
  std::optional<Perception> looked_;  // the last perception, for teach_relation
  ActRecord last_act_;
  std::optional<RelationTeaching> last_relation_;
  std::optional<reconstruction::Reconstruction> last_mental_;
  std::optional<ArmDrawing> last_drawing_;
};

/// Where to draw: `wanted` if no perceived object lies on it (with `margin_m`), else the nearest placement of
/// the same size on a 1 cm grid that is free, on the table and within the arm's vertical reach (0.27 to
/// 0.85 m from its base); nullopt when there is none.
std::optional<sim::DrawingSheet> free_sheet(const Perception& seen, const sim::DrawingSheet& wanted,
                                            const sim::TabletopScene& scene, double margin_m = 0.02);

/// `cloud`'s teachings on the named features only (a sub-schema), for comparing feature sets on the same
/// teachings. Throws InputError naming an unknown feature.
grounding::SemanticPointCloud project(const grounding::SemanticPointCloud& cloud, const std::vector<std::string>& names);

}  // namespace ris::robot
