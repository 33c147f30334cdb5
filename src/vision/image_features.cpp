#include "ris/vision/image_features.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "ris/core/error.h"

namespace ris::vision {

const std::array<std::string, kImageFeatureCount>& image_feature_names() {
  static const std::array<std::string, kImageFeatureCount> names = {
      "centroid_x", "centroid_y", "area",   "rotation", "max_axis", "min_axis", "aspect_ratio", "rectangularity",
      "solidity",   "arc",        "radius", "r_mean",   "r_std",    "g_mean",   "g_std",        "b_mean",
      "b_std",      "h_mean",     "h_std",  "s_mean",   "s_std",    "v_mean",   "v_std"};
  return names;
}

grounding::FeatureSchema image_feature_schema(int width, int height) {
  if (width <= 0 || height <= 0)
    throw InputError(fmt::format("image feature schema: image size {}x{} must be positive", width, height));
  const double w = width, h = height, diag = std::hypot(w, h);
  const auto& n = image_feature_names();
  std::vector<grounding::FeatureDef> defs = {
      {n[kCentroidX], "px", 0.0, w, false},
      {n[kCentroidY], "px down", 0.0, h, false},  // image rows: v grows downwards
      {n[kArea], "px^2", 0.0, w * h, false},
      {n[kRotation], "deg", 0.0, 180.0, true},
      {n[kMaxAxis], "px", 0.0, diag, false},
      {n[kMinAxis], "px", 0.0, diag, false},
      {n[kAspectRatio], "", 0.0, 1.0, false},
      {n[kRectangularity], "", 0.0, 1.0, false},
      {n[kSolidity], "", 0.0, 1.0, false},
      {n[kArc], "px", 0.0, 2.0 * (w + h), false},
      {n[kRadius], "px", 0.0, 0.5 * diag, false},
  };
  const auto color = color_feature_defs();  // in ColorFeatures order, kRMean..kVStd
  defs.insert(defs.end(), color.begin(), color.end());
  return grounding::FeatureSchema(std::move(defs));
}

namespace {
std::vector<std::size_t> indices_of(const grounding::FeatureSchema& schema, const std::vector<std::string>& names) {
  std::vector<std::size_t> idx;
  for (const auto& name : names) {
    const auto i = schema.index_of(name);
    if (!i) {
      std::string known;
      for (const auto& d : schema.defs()) known += (known.empty() ? "" : ", ") + d.name;
      throw InputError(fmt::format("unknown feature '{}': the schema has {}", name, known));
    }
    idx.push_back(*i);
  }
  return idx;
}
}  // namespace

grounding::FeatureSchema select_schema(const grounding::FeatureSchema& schema, const std::vector<std::string>& names) {
  std::vector<grounding::FeatureDef> defs;
  for (std::size_t i : indices_of(schema, names)) defs.push_back(schema[i]);
  return grounding::FeatureSchema(std::move(defs));
}

Eigen::VectorXd select_features(const grounding::FeatureSchema& schema, const Eigen::Ref<const Eigen::VectorXd>& features,
                                const std::vector<std::string>& names) {
  if (static_cast<std::size_t>(features.size()) != schema.size())
    throw InputError(fmt::format("select_features: {} values for a schema of {} features", features.size(), schema.size()));
  const auto idx = indices_of(schema, names);
  Eigen::VectorXd out(static_cast<Eigen::Index>(idx.size()));
  for (std::size_t k = 0; k < idx.size(); ++k) out[static_cast<Eigen::Index>(k)] = features[static_cast<Eigen::Index>(idx[k])];
  return out;
}

cv::RotatedRect contour_geometry(const std::vector<cv::Point>& contour, double area_px, const cv::Point2d& centroid_px,
                      ContourPlacement placement, Eigen::Ref<Eigen::VectorXd> out) {
  out[kCentroidX] = centroid_px.x;
  out[kCentroidY] = centroid_px.y;
  out[kArea] = area_px;

  // Minimum-area rectangle of the contour's pixel centres. For a mask's contour the true boundary lies beyond
  // the outermost pixel centres: on average halfway to the next lattice line of pixel centres parallel to the
  // side (half a pixel for an axis-aligned side, 0.35 px at 45°, almost nothing for a long side at a generic
  // angle, whose pixels sample every offset). That spacing is read off the contour: the smallest positive
  // distance of a contour pixel to the side. Canny's closed edge region reaches one pixel further out (its edge
  // pixels lie outside the object on generic sides, and outside on two and inside on two axis-aligned sides),
  // so its axes are one pixel shorter than that.
  const bool inner = placement == ContourPlacement::inner_pixels;
  const cv::RotatedRect box = cv::minAreaRect(contour);
  cv::Point2f corners[4];
  box.points(corners);
  double side_gap[4] = {0, 0, 0, 0};
  {
    const cv::Point2f centre = box.center;
    for (int k = 0; k < 4; ++k) {
      const cv::Point2f a = corners[k], b = corners[(k + 1) % 4];
      const double len = std::hypot(b.x - a.x, b.y - a.y);
      if (len <= 0.0) {
        side_gap[k] = 0.5;  // a degenerate (one-pixel) side: an axis-aligned pixel
        continue;
      }
      // Inward unit normal of side k.
      double nx = -(b.y - a.y) / len, ny = (b.x - a.x) / len;
      if ((centre.x - a.x) * nx + (centre.y - a.y) * ny < 0) nx = -nx, ny = -ny;
      double spacing = 1.0;
      for (const cv::Point& q : contour) {
        const double d = (q.x - a.x) * nx + (q.y - a.y) * ny;
        if (d > 1e-3 && d < spacing) spacing = d;
      }
      side_gap[k] = 0.5 * spacing;
    }
  }
  const cv::Point2f e1 = corners[1] - corners[0], e2 = corners[2] - corners[1];
  // Side k joins corners k and k+1: e1 is side 0 (opposite side 2), e2 is side 1 (opposite side 3). The length
  // along e1 is bounded by sides 1 and 3, the length along e2 by sides 0 and 2.
  const double edge_offset = inner ? 0.0 : 1.0;
  const double l1 = std::max(0.0, std::hypot(e1.x, e1.y) + side_gap[1] + side_gap[3] - edge_offset);
  const double l2 = std::max(0.0, std::hypot(e2.x, e2.y) + side_gap[0] + side_gap[2] - edge_offset);
  const cv::Point2f longer = l1 >= l2 ? e1 : e2;
  // An object is at least one pixel across, whatever the correction.
  const double max_axis = std::max({1.0, l1, l2}), min_axis = std::max(1.0, std::min(l1, l2));
  const double radius_pad = inner ? 0.0 : -0.5;
  // Counter-clockwise on screen: v grows downwards, so the angle is taken against -v.
  double rotation = std::atan2(-double(longer.y), double(longer.x)) * 180.0 / std::numbers::pi;
  rotation = std::fmod(rotation + 360.0, 180.0);
  if (rotation >= 180.0 - 1e-9) rotation = 0.0;
  out[kRotation] = rotation;
  out[kMaxAxis] = max_axis;
  out[kMinAxis] = min_axis;
  out[kAspectRatio] = min_axis / max_axis;
  out[kRectangularity] = std::min(1.0, area_px / (max_axis * min_axis));

  std::vector<cv::Point> hull;
  cv::convexHull(contour, hull);
  const double hull_area = cv::contourArea(hull);
  out[kSolidity] = hull_area > 0.0 ? std::min(1.0, cv::contourArea(contour) / hull_area) : 1.0;
  out[kArc] = cv::arcLength(contour, true);

  cv::Point2f centre;
  float radius = 0.0f;
  cv::minEnclosingCircle(contour, centre, radius);
  out[kRadius] = std::max(0.0, double(radius) + radius_pad);
  return box;
}

void put_color(const ColorFeatures& color, Eigen::Ref<Eigen::VectorXd> out) {
  for (std::size_t i = 0; i < color.size(); ++i) out[static_cast<Eigen::Index>(kRMean + i)] = color[i];
}

}  // namespace ris::vision
