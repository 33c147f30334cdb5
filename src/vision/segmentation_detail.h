// Pieces shared by the fast and the reference 2D segmentation (not installed).
#pragma once

#include <opencv2/core/types.hpp>

#include "ris/vision/image_segmentation.h"

namespace ris::vision::detail {

/// The morphology element's size for an image: kernel_percent of its width and height, rounded to the nearest
/// odd pixel count (OpenCV's closing with an even element shifts the mask by a pixel).
cv::Size kernel_size(const SegmentationParams& params, cv::Size image);

/// Sorts the objects largest first (ties by position), keeps at most `max_objects` (0: all), and sets the
/// gaze object: the one whose centroid is nearest the image centre.
void order_and_gaze(ImageSegmentation& seg, std::size_t max_objects);

/// True when the bounding box reaches an image edge.
inline bool touches_border(const cv::Rect& r, cv::Size image) {
  return r.x == 0 || r.y == 0 || r.x + r.width == image.width || r.y + r.height == image.height;
}

}  // namespace ris::vision::detail
