#include "ris/vision/overlay.h"

#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ris/core/error.h"

namespace ris::vision {

cv::Mat draw_overlay(const cv::Mat& bgr, const ImageSegmentation& seg, const std::vector<std::string>& labels,
                     std::optional<std::size_t> highlight, const OverlayStyle& style) {
  if (bgr.empty()) throw InputError("overlay: the image is empty");
  if (bgr.cols != seg.width || bgr.rows != seg.height)
    throw InputError(fmt::format("overlay: image {}x{} does not match the segmentation's {}x{}", bgr.cols, bgr.rows,
                                 seg.width, seg.height));
  cv::Mat out;
  if (bgr.channels() == 1) {
    cv::cvtColor(bgr, out, cv::COLOR_GRAY2BGR);
  } else {
    out = bgr.clone();
  }
  const int t = std::max(1, style.thickness_px);
  if (style.mark_gaze) {
    const cv::Point c(seg.width / 2, seg.height / 2);
    const int arm = std::max(6, std::min(seg.width, seg.height) / 40);
    cv::line(out, c - cv::Point(arm, 0), c + cv::Point(arm, 0), style.label, 1, cv::LINE_AA);
    cv::line(out, c - cv::Point(0, arm), c + cv::Point(0, arm), style.label, 1, cv::LINE_AA);
  }
  for (std::size_t k = 0; k < seg.objects.size(); ++k) {
    const ImageObject& o = seg.objects[k];
    const bool hl = highlight && *highlight == k;
    cv::polylines(out, o.contour, true, style.contour, t, cv::LINE_AA);
    cv::Point2f corners[4];
    o.box.points(corners);
    for (int i = 0; i < 4; ++i)
      cv::line(out, corners[i], corners[(i + 1) % 4], hl ? style.highlight : style.box, hl ? 2 * t + 1 : t, cv::LINE_AA);
    if (style.mark_gaze && seg.gaze && *seg.gaze == k)
      cv::circle(out, cv::Point(cvRound(o.pixel.x()), cvRound(o.pixel.y())), 5, style.label, 2, cv::LINE_AA);
    std::string text = k < labels.size() ? labels[k] : fmt::format("#{}", k);
    if (hl) text += " *";
    int baseline = 0;
    const cv::Size ts = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, style.font_scale, 1, &baseline);
    const cv::Rect b = o.box.boundingRect();
    cv::Point org(std::clamp(b.x, 0, std::max(0, out.cols - ts.width)), b.y - 4);
    if (org.y - ts.height < 0) org.y = std::min(out.rows - 2, b.y + b.height + ts.height + 4);
    cv::rectangle(out, cv::Rect(org.x - 1, org.y - ts.height - 2, ts.width + 2, ts.height + baseline + 2),
                  cv::Scalar(40, 40, 40), cv::FILLED);
    cv::putText(out, text, org, cv::FONT_HERSHEY_SIMPLEX, style.font_scale, hl ? style.highlight : style.label, 1,
                cv::LINE_AA);
  }
  return out;
}

void write_image(const std::string& path, const cv::Mat& image) {
  if (image.empty()) throw InputError(fmt::format("cannot write '{}': the image is empty", path));
  const std::filesystem::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw InputError(fmt::format("cannot write image '{}': {}", path, e.what()));
  }
  if (!ok) throw InputError(fmt::format("cannot write image '{}' (unknown extension or unwritable folder)", path));
}

void write_depth_png(const std::string& path, const cv::Mat& depth_m) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".png" && ext != ".PNG") throw InputError(fmt::format("depth image '{}' must name a .png file", path));
  if (depth_m.type() != CV_32FC1)
    throw InputError(fmt::format("depth image '{}': type {} must be CV_32FC1 (metres)", path, depth_m.type()));
  cv::Mat metres = depth_m.clone();
  cv::patchNaNs(metres, 0.0);
  cv::Mat mm;
  metres.convertTo(mm, CV_16UC1, 1000.0);  // rounds, and saturates at 0 and 65535
  write_image(path, mm);
}

}  // namespace ris::vision
