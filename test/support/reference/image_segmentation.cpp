// The 2D pipeline written the straightforward way (reference.h).
#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "ris/core/error.h"
#include "ris/vision/image_features.h"
#include "ris/vision/image_segmentation.h"
#include "reference/reference.h"
#include "vision/segmentation_detail.h"

namespace ris::vision {

ImageSegmentation segment_reference(const cv::Mat& bgr, const SegmentationParams& params) {
  params.validate();
  if (bgr.empty() || bgr.type() != CV_8UC3) throw InputError("segment_reference: expected a non-empty CV_8UC3 image");
  const int idx[3] = {2, 1, 0};  // red, green, blue → BGR plane
  cv::Mat mask;
  switch (params.method) {
    case SegmentationMethod::rgb_subtraction: {
      std::vector<cv::Mat> planes;
      cv::split(bgr, planes);
      cv::Mat diff;
      cv::subtract(planes[idx[int(params.rgb.plus)]], planes[idx[int(params.rgb.minus)]], diff);
      cv::inRange(diff, cv::Scalar(std::ceil(params.rgb.lo)), cv::Scalar(std::floor(params.rgb.hi)), mask);
      if (params.rgb.band == Band::reject) cv::bitwise_not(mask, mask);
      break;
    }
    case SegmentationMethod::hsv_hue: {
      cv::Mat hsv;
      cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
      std::vector<cv::Mat> planes;
      cv::split(hsv, planes);
      const double lo = std::ceil(params.hsv.lo_deg / 2.0), hi = std::floor(params.hsv.hi_deg / 2.0);
      cv::Mat band;
      if (params.hsv.lo_deg <= params.hsv.hi_deg) {
        cv::inRange(planes[0], cv::Scalar(lo), cv::Scalar(hi), band);
      } else {
        cv::Mat a, b;
        cv::inRange(planes[0], cv::Scalar(lo), cv::Scalar(255), a);
        cv::inRange(planes[0], cv::Scalar(0), cv::Scalar(hi), b);
        cv::bitwise_or(a, b, band);
      }
      if (params.hsv.band == Band::reject) cv::bitwise_not(band, band);
      cv::Mat sv;
      cv::inRange(hsv, cv::Scalar(0, std::ceil(params.hsv.min_saturation), std::ceil(params.hsv.min_value)),
                  cv::Scalar(255, 255, 255), sv);
      cv::bitwise_and(band, sv, mask);
      break;
    }
    case SegmentationMethod::canny: {
      cv::Mat gray;
      cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
      if (params.canny.blur_sigma_px > 0.0) cv::GaussianBlur(gray, gray, cv::Size(0, 0), params.canny.blur_sigma_px);
      cv::Canny(gray, mask, params.canny.low_threshold, params.canny.high_threshold, params.canny.aperture);
      break;
    }
    case SegmentationMethod::depth:
      throw InputError("segment_reference: the reference covers the thesis' methods (rgb, hsv, canny), not depth");
  }
  if (params.morphology != Morphology::none) {
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, detail::kernel_size(params, bgr.size()));
    cv::morphologyEx(mask, mask, params.morphology == Morphology::closing ? cv::MORPH_CLOSE : cv::MORPH_OPEN, kernel);
  }
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);

  // Full-frame float colour images: RGB in [0, 255], HSV with H in degrees and S, V scaled to [0, 255].
  cv::Mat bgr_f, hsv_f;
  bgr.convertTo(bgr_f, CV_32FC3, 1.0 / 255.0);
  cv::cvtColor(bgr_f, hsv_f, cv::COLOR_BGR2HSV);
  hsv_f = hsv_f.mul(cv::Scalar(1.0, 255.0, 255.0));
  bgr_f *= 255.0;

  ImageSegmentation out;
  out.width = bgr.cols;
  out.height = bgr.rows;
  for (std::size_t i = 0; i < contours.size(); ++i) {
    cv::Mat object_mask = cv::Mat::zeros(bgr.size(), CV_8UC1);
    cv::drawContours(object_mask, contours, int(i), cv::Scalar(255), cv::FILLED);
    const cv::Moments m = cv::moments(object_mask, true);
    if (m.m00 < params.min_area_px || m.m00 == 0.0) continue;
    ImageObject obj;
    obj.features.resize(kImageFeatureCount);
    const cv::Point2d centroid(m.m10 / m.m00, m.m01 / m.m00);
    obj.box = contour_geometry(contours[i], m.m00, centroid, ContourPlacement::inner_pixels, obj.features);
    cv::Scalar rgb_mean, rgb_std, hsv_mean, hsv_std;
    cv::meanStdDev(bgr_f, rgb_mean, rgb_std, object_mask);
    cv::meanStdDev(hsv_f, hsv_mean, hsv_std, object_mask);
    const ColorFeatures c = {rgb_mean[2], rgb_std[2], rgb_mean[1], rgb_std[1], rgb_mean[0], rgb_std[0],
                             hsv_mean[0], hsv_std[0], hsv_mean[1], hsv_std[1], hsv_mean[2], hsv_std[2]};
    put_color(c, obj.features);
    obj.contour = contours[i];
    obj.pixel = {centroid.x, centroid.y};
    obj.touches_border = detail::touches_border(cv::boundingRect(contours[i]), bgr.size());
    out.objects.push_back(std::move(obj));
  }
  detail::order_and_gaze(out, params.max_objects);
  return out;
}

}  // namespace ris::vision
