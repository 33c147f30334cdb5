// Imagination that the robot itself recognizes (issue 16): each of the Token Test's 20 tokens is left out of
// training in turn; the robot, taught the other 19 as in the Token Test (each alone at a random distance, named
// in three words), imagines the one it never saw from its words, draws it on the empty table with the arm
// (coloured in with a pen of its colour), looks at the drawing with its camera, and ranks the 20 descriptions by
// how near each one's prediction lies to what it sees. Right when the drawn token's own description is first.
//
// The drawing is found by Canny edges (the depth camera cannot see ink) and measured like any object: the
// recognition features of the Token Test (metric area from the table's depth, rectangularity, hue, saturation,
// value), compared with the recognizer's own metric. The mental image's circularity is reported per token.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "ris/core/config.h"
#include "ris/inference/predictor_factory.h"
#include "ris/robot/sim_robot.h"
#include "ris/vision/image_segmentation.h"

namespace ris::experiments {

struct ImaginationLoopParams {
  std::uint64_t seed = 1;          ///< The layout, the training views and distances, the evolution.
  std::string world = "realistic"; ///< "ideal" or "realistic" (the robot calibrates its camera first).
  std::string predictor = inference::kDefaultPredictor;
  inference::PredictorConfig config;
  /// The robot: ris' defaults, with its drawings coloured in (robot.drawing.fill).
  robot::SimRobotParams robot = [] {
    robot::SimRobotParams p;
    p.drawing.fill = true;
    return p;
  }();
  /// The tokens left out in turn (sim names, e.g. "black_small_disc"); empty: all 20.
  std::vector<std::string> left_out;
  double show_distance_min_m = 0.55, show_distance_max_m = 1.0;  ///< Training: camera to token [m].
  /// How the camera finds the drawing on the table: Canny edges of each colour channel, the outline filled;
  /// objects of 60 px or more. The thresholds are low, the edges in colour and the closing wide, for ink whose
  /// grey level is near the table's (yellow or lime on grey).
  vision::SegmentationParams drawing_segmentation = [] {
    vision::SegmentationParams p;
    p.method = vision::SegmentationMethod::canny;
    p.canny.low_threshold = 20.0;
    p.canny.high_threshold = 60.0;
    p.canny.blur_sigma_px = 1.5;
    p.canny.colour = true;
    p.kernel_percent = 2.0;  // closes the gaps of a faint outline
    p.min_area_px = 60.0;
    return p;
  }();
  /// Throws InputError naming the bad value.
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("seed", seed)("world", world)("predictor", predictor)("config", config)("robot", robot)("left_out", left_out)(
        "show_distance_min_m", show_distance_min_m)("show_distance_max_m", show_distance_max_m)(
        "drawing_segmentation", drawing_segmentation);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static ImaginationLoopParams from_json(const nlohmann::json& j, const std::string& path = "imagination_loop") {
    return config::from_json<ImaginationLoopParams>(j, path);
  }
};

/// One token left out, imagined, drawn, seen and recognized.
struct ImaginedToken {
  std::string token;                ///< Its sim name.
  std::vector<std::string> words;   ///< What was asked ("small", "black", "circle").
  std::string reply;                ///< The robot's answer to "imagine ...".
  bool drawn = false;               ///< The arm drew it.
  double circularity = 0.0;         ///< The mental image's.
  /// The descriptions (words joined) by their prediction's distance to the drawing as seen, nearest first; empty
  /// when the camera found no drawing.
  std::vector<std::pair<std::string, double>> ranking;
  int rank = 0;                     ///< Of its own description, 1 = first; 0: not seen.
  cv::Mat mental;                   ///< The mental image.
  cv::Mat seen;                     ///< The camera's view of the drawing, the object found outlined.
};

struct ImaginationLoopResult {
  ImaginationLoopParams params;
  std::vector<ImaginedToken> tokens;
  double calibration_error_m = 0.0;  ///< Worst camera position error after calibration (realistic world) [m].
  double seconds = 0.0;
  int ranked_first() const;
  /// The lowest circularity of the circles imagined (a circle that could not be imagined has none; 1 when none was).
  double lowest_circle_circularity() const;
  nlohmann::json to_json() const;
};

/// Runs the loop; the teachings go to a fresh store at `db` (replaced if there). Progress lines go to `progress`.
ImaginationLoopResult run_imagination_loop(const ImaginationLoopParams& params, const std::filesystem::path& db,
                                           const std::function<void(const std::string&)>& progress = {});

/// report.md (per token: the rank, the three nearest descriptions, the circularity), imagination_loop.png (per
/// token the mental image and the camera's view of the drawing) and imagination_loop.json. Returns the files.
std::vector<std::filesystem::path> write_imagination_loop_report(const ImaginationLoopResult& result,
                                                                 const std::filesystem::path& dir);

}  // namespace ris::experiments
