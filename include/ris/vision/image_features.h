// The features of one object segmented in a 2D image (thesis 4.1.3), in a named, ordered schema.
//
// The thesis lists, per contour: centroid (x, y), area, rotation, maximum and minimum axis, aspect ratio,
// rectangularity, solidity, arc and radius, then mean and standard deviation of R, G, B and of H, S, V. That
// list holds 23 scalars; the thesis' count of 22 (4.2.2) leaves one out without naming it. ris computes all 23,
// and circularity after them (24 in all), and an experiment picks the subset it uses by name
// (FeatureSchema::select()).
//
// Measurement conventions (pixel-extent, so that a one-pixel-wide object has axis 1):
//  - area: the number of pixels inside the contour, boundary included (M00 of the filled region); for Canny,
//    whose edge pixels straddle the boundary, each edge pixel counts one half;
//  - centroid: M10/M00, M01/M00 of that region, in OpenCV pixel coordinates (u right, v down) [px];
//  - max/min axis: the sides of the minimum-area rectangle of the contour's pixel centres, each side moved out
//    to where the boundary lies on average: halfway to the next lattice line of pixel centres parallel to it
//    (0.5 px for an axis-aligned side, 0.35 px at 45°, ~0 for a long side at a generic angle);
//  - rotation: the direction of the maximum axis, counter-clockwise from the image's +u axis as seen on the
//    screen, in [0, 180) degrees (periodic);
//  - rectangularity: area / (max axis · min axis), at most 1;
//  - solidity: contour polygon area / convex hull area (both through the pixel centres), 1 for degenerate
//    (zero-area) contours;
//  - arc: the closed contour's length through the boundary pixel centres [px];
//  - radius: the minimum enclosing circle of the contour's pixel centres [px] (ContourPlacement);
//  - colour: see color.h (R, G, B, S, V in [0, 255]; H in degrees);
//  - circularity (ris, beyond the thesis' list, last): 4π A / P² of the contour polygon through the pixel
//    centres simplified to within 0.75 px (which takes the pixel staircase out of the perimeter), A its area
//    and P its length: 1 for a disc, π/4 for a square, towards 0 for a sliver; 0 for a contour of no area.
//    Rectangularity cannot tell a disc from an octagon or a blob; this can.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/types.hpp>

#include "ris/features/feature_schema.h"
#include "ris/vision/color.h"

namespace ris::vision {

/// Positions in the feature vector of image_feature_schema().
enum ImageFeature : std::size_t {
  kCentroidX, kCentroidY, kArea, kRotation, kMaxAxis, kMinAxis, kAspectRatio, kRectangularity, kSolidity, kArc,
  kRadius, kRMean, kRStd, kGMean, kGStd, kBMean, kBStd, kHMean, kHStd, kSMean, kSStd, kVMean, kVStd, kCircularity,
  kImageFeatureCount
};

/// The feature names in schema order ("centroid_x", ..., "v_std", "circularity").
const std::array<std::string, kImageFeatureCount>& image_feature_names();

/// The schema of the 24 image features (the thesis' 23 and circularity) for images of `width` × `height` pixels: units (centroid_y's is "px down",
/// marking the image convention, so a store taught with y up is told apart), and the ranges the
/// Grounding Core normalizes by (centroid over the image, area over the image area, axes, arc and radius over
/// the image diagonal, colours over [0, 255], hue and rotation periodic). Throws InputError on a non-positive size.
features::FeatureSchema image_feature_schema(int width, int height);

/// The names of the image features a store works in: its schema's names when they are all image features,
/// every image feature when the schema is empty. Throws InputError when a feature is not an image feature (the
/// store was taught from another sensor).
std::vector<std::string> image_feature_subset(const features::FeatureSchema& store_schema);

/// What a store keeps of the objects measured on a `width` × `height` image: the schema it must hold (the
/// store's image features, or `keep` when given, at this image's size) and, per object, the values of those.
struct StoredImageFeatures {
  features::FeatureSchema schema;
  std::vector<std::string> names;
  features::FeatureSchema image;  ///< All 24 at the image's size.
  /// `all`: the 24 image features of an object (ImageObject::features).
  Eigen::VectorXd values(const Eigen::VectorXd& all) const { return image.select(all, names); }
};
/// Throws InputError as image_feature_subset does, or naming a `keep` name that is not an image feature.
StoredImageFeatures stored_image_features(const features::FeatureSchema& store_schema, int width, int height,
                                          const std::vector<std::string>& keep = {});

/// The canvas (width, height) [px] of a store taught from images: the image size its pixel features were
/// declared for. Throws InputError, its message starting with `context` (e.g. "ris imagine"), when the store's
/// features are not the image features of one image size (e.g. the spatial experiment's y points up).
std::pair<int, int> image_canvas(const features::FeatureSchema& schema, const std::string& context);

/// Where a contour runs relative to the object's true boundary.
enum class ContourPlacement {
  inner_pixels,  ///< Through the centres of the object's outermost pixels, half a pixel inside the boundary
                 ///< (contours of a filled mask): the box's sides move out to the boundary.
  edge_pixels,   ///< Around Canny's closed edge pixels, which reach about one pixel beyond the object: the
                 ///< box's sides move out to the lattice line and the axes lose one pixel; radius −0.5 px.
};

/// The geometric features (centroid to radius) of a contour whose region has `area_px` pixels with centroid
/// `centroid_px`; writes entries kCentroidX..kRadius of `out` and returns the minimum-area rectangle they were
/// measured on (of the contour's pixel centres, as OpenCV gives it).
cv::RotatedRect contour_geometry(const std::vector<cv::Point>& contour, double area_px, const cv::Point2d& centroid_px,
                      ContourPlacement placement, Eigen::Ref<Eigen::VectorXd> out);

/// Writes the 12 colour features into entries kRMean..kVStd of `out`.
void put_color(const ColorFeatures& color, Eigen::Ref<Eigen::VectorXd> out);

}  // namespace ris::vision
