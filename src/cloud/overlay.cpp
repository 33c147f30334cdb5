#include "ris/cloud/overlay.h"

#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "ris/core/error.h"

namespace ris::cloud {

cv::Mat draw_cloud_overlay(const ColorCloud& cloud, const CloudSegmentation& seg, const vision::PinholeIntrinsics& intrinsics,
                           int width, int height) {
  if (width <= 0 || height <= 0) throw InputError(fmt::format("cloud overlay: size {}x{} must be positive", width, height));
  intrinsics.validate();
  // Which object each input point belongs to (-1: none).
  std::vector<int> owner(cloud.size(), -1);
  for (const CloudObject& o : seg.objects)
    for (const auto i : o.indices)
      if (static_cast<std::size_t>(i) < owner.size()) owner[static_cast<std::size_t>(i)] = static_cast<int>(o.index);

  cv::Mat out(height, width, CV_8UC3, cv::Scalar(30, 30, 30));
  cv::Mat depth(height, width, CV_32FC1, cv::Scalar(std::numeric_limits<float>::infinity()));
  const cv::Vec3b blue(200, 90, 30), red(40, 40, 220);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || p.z <= 0.0f) continue;
    const Eigen::Vector2d px = intrinsics.project(Eigen::Vector3d(p.x, p.y, p.z));
    if (!(px.x() > -1.0 && px.x() < width && px.y() > -1.0 && px.y() < height)) continue;  // also NaN, huge
    const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
    if (u < 0 || v < 0 || u >= width || v >= height || p.z >= depth.at<float>(v, u)) continue;
    depth.at<float>(v, u) = p.z;
    cv::Vec3b c;
    if (owner[i] < 0) {
      const int grey = (p.r + p.g + p.b) / 6 + 40;  // background and planes: dimmed grey
      c = cv::Vec3b(grey, grey, grey);
    } else {
      c = seg.gaze_index && static_cast<std::size_t>(owner[i]) == *seg.gaze_index ? red : blue;
    }
    out.at<cv::Vec3b>(v, u) = c;
  }
  for (const CloudObject& o : seg.objects) {
    if (o.centroid.z() <= 0.0) continue;
    const Eigen::Vector2d px = intrinsics.project(o.centroid);
    if (!(std::abs(px.x()) < 1e6 && std::abs(px.y()) < 1e6)) continue;
    const std::string text = fmt::format("#{} {:.2f} m{}", o.index, o.centroid.z(), o.at_gaze ? " gaze" : "");
    const cv::Point org(static_cast<int>(px.x()) - 30, static_cast<int>(px.y()) - 10);
    cv::putText(out, text, org, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  return out;
}

}  // namespace ris::cloud
