// A picture of a 3D segmentation in the style of thesis Figure 4.3: the cloud projected through the camera,
// objects in blue, the object at the centre of the gaze in red, removed planes greyed, each object labelled.
#pragma once

#include <opencv2/core/mat.hpp>

#include "ris/vision/camera.h"
#include "ris/cloud/segmentation.h"

namespace ris::cloud {

/// Renders `seg` of `cloud` as seen by a `width` × `height` camera with `intrinsics` (points behind the camera
/// or outside the image are skipped; the nearest point wins a pixel). Throws InputError on a non-positive size or
/// bad intrinsics.
cv::Mat draw_cloud_overlay(const ColorCloud& cloud, const CloudSegmentation& seg, const vision::PinholeIntrinsics& intrinsics,
                           int width, int height);

}  // namespace ris::cloud
