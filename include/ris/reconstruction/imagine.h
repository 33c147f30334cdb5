// Imagination (thesis I_2B end to end): words → prediction (I_1) → a target on a canvas → a mental image
// evolved to match it (reconstruct()). `ris imagine`, `ris sim draw`, SimRobot::imagine and the drawing
// experiments all go through imagine(); what differs between them is the canvas policy.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ris/features/feature_schema.h"
#include "ris/grounding/semantic_point_cloud.h"
#include "ris/inference/prediction.h"
#include "ris/reconstruction/reconstruction.h"

namespace ris::reconstruction {

/// Where a mental image is drawn, and which of the predicted features it is asked to show.
struct CanvasPolicy {
  enum class Kind {
    given,  ///< `canvas` as it is; the target is every feature of the schema (each must be an image feature).
    image,  ///< The image a store was taught from (vision::image_canvas: its pixel features' ranges, checked
            ///< to be the image features of one image size); the target is every feature.
    robot,  ///< The image canvas when the schema has centroid_x and centroid_y, else a sheet of `sheet_width_m`
            ///< × `sheet_height_m` at `px_per_m`; the target keeps what a drawing can show (on a sheet, the
            ///< metric area becomes an area in pixels and pixel-measured features are left out) and the area is
            ///< weighted by the canvas' size over the object's (1 to 50), so a small object keeps its size.
  };
  Kind kind = Kind::image;
  Canvas canvas;                    ///< given: the canvas.
  double sheet_width_m = 0.2;       ///< robot: the sheet drawn on [m].
  double sheet_height_m = 0.2;      ///< robot: [m]
  double px_per_m = 500.0;          ///< robot: canvas pixels per metre of the sheet [px/m].
  std::string context = "imagine";  ///< Errors start with this (the command or component asking).

  static CanvasPolicy given(int width, int height);
  static CanvasPolicy image(std::string context);
  static CanvasPolicy robot(double sheet_width_m, double sheet_height_m, double px_per_m);
};

/// The canvas `policy` gives a store with `schema`. Throws InputError (starting with the policy's context) when
/// the schema has none (image: not the image features of one image size).
Canvas imagination_canvas(const features::FeatureSchema& schema, const CanvasPolicy& policy);

/// The target of a predicted point (raw, in `schema`'s order) on `canvas`. Throws InputError when nothing of it
/// can be drawn (robot) or a feature is not an image feature (given, image).
ShapeTarget imagination_target(const features::FeatureSchema& schema, const Eigen::VectorXd& predicted,
                               const Canvas& canvas, const CanvasPolicy& policy);

/// What was imagined: the prediction it started from, the target and canvas it was drawn for, and the mental
/// image (Reconstruction: image, stroke, achieved features, log).
struct Imagination {
  inference::Prediction prediction;
  ShapeTarget target;
  Canvas canvas;
  Reconstruction result;
};

/// Imagines the object of a prediction made on `cloud`.
Imagination imagine(const grounding::SemanticPointCloud& cloud, const inference::Prediction& prediction,
                    const CanvasPolicy& policy, const ReconstructionParams& params,
                    const std::function<void(const evolution::GenerationLog&)>& progress = {});

/// Predicts the object `words` describe with `predictor` and imagines it. The canvas is checked before the
/// prediction is made. Throws what the predictor throws (UnknownWordError, ...) and InputError as above.
Imagination imagine(const grounding::SemanticPointCloud& cloud, const std::vector<std::string>& words,
                    inference::Predictor& predictor, const CanvasPolicy& policy, const ReconstructionParams& params,
                    const std::function<void(const evolution::GenerationLog&)>& progress = {});

}  // namespace ris::reconstruction
