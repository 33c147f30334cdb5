#include "ris/reconstruction/imagine.h"
#include "ris/features/names.h"

#include <algorithm>
#include <cmath>

#include "ris/core/error.h"
#include "ris/vision/image_features.h"
#include "ris/vision/image_segmentation.h"

namespace ris::reconstruction {

namespace fn = features::name;

namespace {

// The pixel-measured image features: meaningless on a canvas other than the image they were taught from.
bool pixel_measured(const std::string& name) {
  return name == fn::centroid_x || name == fn::centroid_y || name == fn::area || name == fn::max_axis || name == fn::min_axis ||
         name == fn::arc || name == fn::radius;
}

bool has_image_canvas(const features::FeatureSchema& schema) {
  return schema.index_of(fn::centroid_x) && schema.index_of(fn::centroid_y);
}

// What a robot's drawing can show of a prediction: image features as they are on the image's canvas; on a
// sheet, the metric area in pixels and the features that do not depend on the image.
ShapeTarget robot_target(const features::FeatureSchema& schema, const Eigen::VectorXd& predicted,
                         const Canvas& canvas, const CanvasPolicy& policy) {
  const auto& image_names = vision::image_feature_names();
  const bool image_canvas = has_image_canvas(schema);
  std::vector<std::string> names;
  std::vector<double> values;
  for (std::size_t i = 0; i < schema.size(); ++i) {
    const std::string& n = schema[i].name;
    const double v = predicted[static_cast<Eigen::Index>(i)];
    if (n == fn::metric_area) {
      if (!image_canvas && !schema.index_of(fn::area)) {
        names.push_back(fn::area);
        values.push_back(v * policy.px_per_m * policy.px_per_m);
      }
    } else if (std::find(image_names.begin(), image_names.end(), n) != image_names.end() &&
               (image_canvas || !pixel_measured(n))) {
      names.push_back(n);
      values.push_back(v);
    }
  }
  if (names.empty()) throw InputError(policy.context + ": the store's features say nothing a drawing can show");
  ShapeTarget target;
  target.names = names;
  target.values = Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  // The area's error is normalized by the canvas' area, of which a tabletop object is a few per cent: weighted
  // up to count relative to the object's own size (a quarter of the canvas weighs 1), or the search keeps the
  // shape and misses the size (a small circle drawn 4.5 times too large).
  target.weights = Eigen::VectorXd::Ones(target.values.size());
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == fn::area && values[i] > 0)
      target.weights[Eigen::Index(i)] = std::clamp(0.25 * canvas.width * canvas.height / values[i], 1.0, 50.0);
  return target;
}

}  // namespace

CanvasPolicy CanvasPolicy::given(int width, int height) {
  CanvasPolicy p;
  p.kind = Kind::given;
  p.canvas.width = width;
  p.canvas.height = height;
  return p;
}

CanvasPolicy CanvasPolicy::image(std::string context) {
  CanvasPolicy p;
  p.kind = Kind::image;
  p.context = std::move(context);
  return p;
}

CanvasPolicy CanvasPolicy::robot(double sheet_width_m, double sheet_height_m, double px_per_m) {
  CanvasPolicy p;
  p.kind = Kind::robot;
  p.sheet_width_m = sheet_width_m;
  p.sheet_height_m = sheet_height_m;
  p.px_per_m = px_per_m;
  return p;
}

Canvas imagination_canvas(const features::FeatureSchema& schema, const CanvasPolicy& policy) {
  switch (policy.kind) {
    case CanvasPolicy::Kind::given:
      return policy.canvas;
    case CanvasPolicy::Kind::image: {
      const auto [width, height] = vision::image_canvas(schema, policy.context);
      return Canvas{width, height};
    }
    case CanvasPolicy::Kind::robot:
      break;
  }
  Canvas canvas;
  if (has_image_canvas(schema)) {
    canvas.width = static_cast<int>(std::lround(schema[*schema.index_of(fn::centroid_x)].hi));
    canvas.height = static_cast<int>(std::lround(schema[*schema.index_of(fn::centroid_y)].hi));
  } else {
    canvas.width = static_cast<int>(std::lround(policy.sheet_width_m * policy.px_per_m));
    canvas.height = static_cast<int>(std::lround(policy.sheet_height_m * policy.px_per_m));
  }
  return canvas;
}

ShapeTarget imagination_target(const features::FeatureSchema& schema, const Eigen::VectorXd& predicted,
                               const Canvas& canvas, const CanvasPolicy& policy) {
  if (static_cast<std::size_t>(predicted.size()) != schema.size())
    throw InputError(policy.context + ": a prediction of " + std::to_string(predicted.size()) +
                     " features for a schema of " + std::to_string(schema.size()));
  if (policy.kind == CanvasPolicy::Kind::robot) return robot_target(schema, predicted, canvas, policy);
  // On the image's own canvas the pixel area carries the size; the metric area (a camera with depth, ris sim
  // teach) would need a distance the canvas does not have.
  ShapeTarget target;
  std::vector<double> values;
  for (std::size_t i = 0; i < schema.size(); ++i) {
    if (schema[i].name == fn::metric_area) continue;
    target.names.push_back(schema[i].name);
    values.push_back(predicted[static_cast<Eigen::Index>(i)]);
  }
  target.values = Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  return target;
}

namespace {

Imagination imagine_on(const Canvas& canvas, const grounding::SemanticPointCloud& cloud,
                       const inference::Prediction& prediction, const CanvasPolicy& policy,
                       const ReconstructionParams& params, const std::function<void(const evolution::GenerationLog&)>& progress) {
  Imagination out;
  out.canvas = canvas;
  out.target = imagination_target(cloud.schema(), prediction.point, out.canvas, policy);
  out.prediction = prediction;
  out.result = reconstruct(out.target, out.canvas, params, progress);
  return out;
}

}  // namespace

Imagination imagine(const grounding::SemanticPointCloud& cloud, const inference::Prediction& prediction,
                    const CanvasPolicy& policy, const ReconstructionParams& params,
                    const std::function<void(const evolution::GenerationLog&)>& progress) {
  return imagine_on(imagination_canvas(cloud.schema(), policy), cloud, prediction, policy, params, progress);
}

Imagination imagine(const grounding::SemanticPointCloud& cloud, const std::vector<std::string>& words,
                    inference::Predictor& predictor, const CanvasPolicy& policy, const ReconstructionParams& params,
                    const std::function<void(const evolution::GenerationLog&)>& progress) {
  const Canvas canvas = imagination_canvas(cloud.schema(), policy);  // a store that cannot be drawn is said first
  return imagine_on(canvas, cloud, predictor.predict(cloud, words), policy, params, progress);
}

}  // namespace ris::reconstruction
