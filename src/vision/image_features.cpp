#include "ris/vision/image_features.h"
#include "ris/features/names.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "ris/core/error.h"

namespace ris::vision {

namespace fn = features::name;

const std::array<std::string, kImageFeatureCount>& image_feature_names() {
  static const std::array<std::string, kImageFeatureCount> names = {
      fn::centroid_x, fn::centroid_y, fn::area,   fn::rotation, fn::max_axis, fn::min_axis, fn::aspect_ratio, fn::rectangularity,
      fn::solidity,   fn::arc,        fn::radius, fn::r_mean,   fn::r_std,    fn::g_mean,   fn::g_std,        fn::b_mean,
      fn::b_std,      fn::h_mean,     fn::h_std,  fn::s_mean,   fn::s_std,    fn::v_mean,   fn::v_std,    fn::circularity};
  return names;
}

features::FeatureSchema image_feature_schema(int width, int height) {
  if (width <= 0 || height <= 0)
    throw InputError(fmt::format("image feature schema: image size {}x{} must be positive", width, height));
  const double w = width, h = height, diag = std::hypot(w, h);
  const auto& n = image_feature_names();
  std::vector<features::FeatureDef> defs = {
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
  defs.push_back({n[kCircularity], "", 0.0, 1.0, false});
  return features::FeatureSchema(std::move(defs));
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

  // The hull's points in a buffer kept per thread: no allocation per object once it has grown.
  thread_local std::vector<cv::Point> hull;
  cv::convexHull(contour, hull);
  const double hull_area = cv::contourArea(hull);
  out[kSolidity] = hull_area > 0.0 ? std::min(1.0, cv::contourArea(contour) / hull_area) : 1.0;
  out[kArc] = cv::arcLength(contour, true);
  {
    thread_local std::vector<cv::Point> simple;
    cv::approxPolyDP(contour, simple, 0.75, true);
    const double a = cv::contourArea(simple), p = cv::arcLength(simple, true);
    out[kCircularity] = p > 0.0 ? std::clamp(4.0 * std::numbers::pi * a / (p * p), 0.0, 1.0) : 0.0;
  }

  cv::Point2f centre;
  float radius = 0.0f;
  // The smallest circle around the contour is the one around its hull. OpenCV's search is cubic in the points in
  // the worst case: on the long, ragged edge contours of a real photograph (smarties.png by Canny) it took 80 % of
  // the frame; the hull has a few dozen points.
  cv::minEnclosingCircle(hull, centre, radius);
  out[kRadius] = std::max(0.0, double(radius) + radius_pad);
  return box;
}

void put_color(const ColorFeatures& color, Eigen::Ref<Eigen::VectorXd> out) {
  for (std::size_t i = 0; i < color.size(); ++i) out[static_cast<Eigen::Index>(kRMean + i)] = color[i];
}

std::vector<std::string> image_feature_subset(const features::FeatureSchema& store_schema) {
  const auto& all = image_feature_names();
  if (store_schema.empty()) return {all.begin(), all.end()};
  std::vector<std::string> names;
  for (const auto& d : store_schema.defs()) {
    if (d.name == fn::metric_area)
      throw InputError(fmt::format("the store's feature '{}' needs depth: this store was taught from a camera with depth "
                                   "(ris sim teach), and plain images cannot be measured on it; use another --db",
                                   d.name));
    if (std::find(all.begin(), all.end(), d.name) == all.end()) {
      throw InputError(fmt::format(
          "the store's feature '{}' is not an image feature: this store was not taught from images (its schema: "
          "'ris schema'); use another --db",
          d.name));
    }
    names.push_back(d.name);
  }
  return names;
}

StoredImageFeatures stored_image_features(const features::FeatureSchema& store_schema, int width, int height,
                                          const std::vector<std::string>& keep) {
  StoredImageFeatures out;
  out.image = image_feature_schema(width, height);
  out.names = keep.empty() ? image_feature_subset(store_schema) : keep;
  out.schema = out.image.select(out.names);
  return out;
}

std::pair<int, int> image_canvas(const features::FeatureSchema& schema, const std::string& context) {
  // The image features, and the metric area a camera with depth adds (ris sim teach), which no canvas shows.
  std::vector<std::string> image_names;
  for (const auto& d : schema.defs())
    if (d.name != fn::metric_area) image_names.push_back(d.name);
  const features::FeatureSchema image_schema = schema.select(image_names);
  image_feature_subset(image_schema);  // names a store that was not taught from images
  int width = 0, height = 0;
  for (const auto& d : image_schema.defs()) {
    if (d.name == fn::centroid_x) width = static_cast<int>(std::lround(d.hi));
    if (d.name == fn::centroid_y) height = static_cast<int>(std::lround(d.hi));
  }
  if (width < 8 || height < 8)
    throw InputError(context + ": the store's schema has no centroid_x and centroid_y, so the canvas size is unknown");
  // Drawings are measured in image conventions (v down, ranges of a width × height image): the store must have
  // been taught in them, not merely with the same names.
  const features::FeatureSchema expected = image_feature_schema(width, height).select(image_names);
  for (std::size_t i = 0; i < image_names.size(); ++i)
    if (!(expected[i].lo == image_schema[i].lo && expected[i].hi == image_schema[i].hi &&
          expected[i].periodic == image_schema[i].periodic && expected[i].unit == image_schema[i].unit))
      throw InputError(fmt::format(
          "{}: the store's feature '{}' ({}, range {}..{}) is not the image feature of a {}x{} image ({}, range {}..{}); "
          "it needs a store taught from images (ris teach --image, ris sim teach, or ris experiment drawing)",
          context, image_names[i], image_schema[i].unit, image_schema[i].lo, image_schema[i].hi, width, height, expected[i].unit,
          expected[i].lo, expected[i].hi));
  return {width, height};
}

}  // namespace ris::vision
