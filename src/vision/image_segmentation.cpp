#include "ris/vision/image_segmentation.h"
#include "ris/features/names.h"

#include <algorithm>
#include <cassert>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <fmt/format.h>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include <Eigen/Eigenvalues>

#include "ris/core/error.h"
#include "ris/vision/image_features.h"
#include "segmentation_detail.h"

namespace ris::vision {

namespace fn = features::name;

// ---- names ---------------------------------------------------------------------------------------------------

SegmentationMethod parse_segmentation_method(const std::string& name) {
  return kSegmentationMethods.parse(name, "segmentation method");
}

std::string to_string(SegmentationMethod m) { return kSegmentationMethods.name(m); }

// ---- parameters ----------------------------------------------------------------------------------------------

void SegmentationParams::validate() const {
  auto level = [](const char* name, double v) {
    if (!std::isfinite(v) || v < 0.0 || v > 255.0)
      throw InputError(fmt::format("segmentation: {} = {} must be an 8-bit level in [0, 255]", name, v));
  };
  level("rgb.lo", rgb.lo);
  level("rgb.hi", rgb.hi);
  level("grey_chroma", grey_chroma);
  if (rgb.lo > rgb.hi) throw InputError(fmt::format("segmentation: rgb.lo = {} exceeds rgb.hi = {}", rgb.lo, rgb.hi));
  if (rgb.plus == rgb.minus)
    throw InputError("segmentation: rgb.plus and rgb.minus are the same layer (" + kChannels.name(rgb.plus) +
                     "); their difference is always 0");
  for (const auto& [name, v] : {std::pair{"hsv.lo_deg", hsv.lo_deg}, std::pair{"hsv.hi_deg", hsv.hi_deg}})
    if (!std::isfinite(v) || v < 0.0 || v > 360.0)
      throw InputError(fmt::format("segmentation: {} = {} must be a hue in [0, 360] degrees", name, v));
  level("hsv.min_saturation", hsv.min_saturation);
  level("hsv.min_value", hsv.min_value);
  if (!std::isfinite(canny.low_threshold) || !std::isfinite(canny.high_threshold) || canny.low_threshold < 0.0 ||
      canny.high_threshold < canny.low_threshold)
    throw InputError(fmt::format("segmentation: canny thresholds {} / {} must satisfy 0 <= low <= high",
                                 canny.low_threshold, canny.high_threshold));
  if (canny.aperture != 3 && canny.aperture != 5 && canny.aperture != 7)
    throw InputError(fmt::format("segmentation: canny.aperture = {} must be 3, 5 or 7", canny.aperture));
  if (!std::isfinite(canny.blur_sigma_px) || canny.blur_sigma_px < 0.0)
    throw InputError(fmt::format("segmentation: canny.blur_sigma_px = {} must be >= 0", canny.blur_sigma_px));
  if (!(std::isfinite(depth.min_height_m) && depth.min_height_m > 0.0 && depth.max_height_m > depth.min_height_m))
    throw InputError(fmt::format("segmentation: depth heights {} / {} m must satisfy 0 < min_height_m < max_height_m",
                                 depth.min_height_m, depth.max_height_m));
  if (!(std::isfinite(depth.inlier_m) && depth.inlier_m > 0.0))
    throw InputError(fmt::format("segmentation: depth.inlier_m = {} must be positive", depth.inlier_m));
  if (depth.iterations < 1) throw InputError(fmt::format("segmentation: depth.iterations = {} must be at least 1", depth.iterations));
  if (depth.stride_px < 1) throw InputError(fmt::format("segmentation: depth.stride_px = {} must be at least 1", depth.stride_px));
  if (depth.smoothing_px < 0 || depth.smoothing_px > 50)
    throw InputError(fmt::format("segmentation: depth.smoothing_px = {} must be in 0..50", depth.smoothing_px));
  if (depth.colour_outline_px < 0 || depth.colour_outline_px > 20)
    throw InputError(fmt::format("segmentation: depth.colour_outline_px = {} must be in 0..20", depth.colour_outline_px));
  if (!std::isfinite(kernel_percent) || kernel_percent < 0.0 || kernel_percent > 50.0)
    throw InputError(fmt::format("segmentation: kernel_percent = {} must be in [0, 50] percent of the image", kernel_percent));
  if (!std::isfinite(min_area_px) || min_area_px < 0.0)
    throw InputError(fmt::format("segmentation: min_area_px = {} must be >= 0 pixels", min_area_px));
}

// ---- segmentation --------------------------------------------------------------------------------------------

ImageSegmenter::ImageSegmenter(SegmentationParams params) : params_(std::move(params)) { params_.validate(); }

ImageSegmentation ImageSegmenter::segment(const cv::Mat& bgr) {
  Frame f;
  f.bgr = bgr;
  return segment(f);
}

ImageSegmentation ImageSegmenter::segment(const Frame& frame) {
  ImageSegmentation out;
  segment(frame, out);
  return out;
}

namespace {

int channel_offset(Channel c) { return c == Channel::blue ? 0 : c == Channel::green ? 1 : 2; }  // BGR order

bool in_band(double x, double lo, double hi, Band band) {
  const bool inside = x >= lo && x <= hi;
  return band == Band::pass ? inside : !inside;
}

}  // namespace

namespace {
// Depth in metres at (x, y) of a CV_32FC1 [m] or CV_16UC1 [mm] image; 0 for no reading.
inline double depth_at(const cv::Mat& depth, int y, int x) {
  const double z = depth.type() == CV_32FC1 ? double(depth.ptr<float>(y)[x]) : 0.001 * depth.ptr<std::uint16_t>(y)[x];
  return std::isfinite(z) && z > 0.0 ? z : 0.0;
}
}  // namespace

void ImageSegmenter::make_depth_mask(const Frame& frame) {
  if (frame.depth.empty() || !frame.intrinsics)
    throw InputError(fmt::format("segmentation: the depth method needs a depth image and intrinsics, and the frame "
                                 "from '{}' has {}", frame.source,
                                 frame.depth.empty() ? "no depth image" : "no intrinsics"));
  const auto& dp = params_.depth;
  const PinholeIntrinsics& k = *frame.intrinsics;
  const int rows = frame.depth.rows, cols = frame.depth.cols;
  const cv::Mat* depth = &frame.depth;
  if (dp.smoothing_px > 0) {
    // The mean of the readings around each pixel: box sums of the readings and of their count.
    depth_m_.create(rows, cols, CV_32FC1);
    valid_.create(rows, cols, CV_32FC1);
    for (int y = 0; y < rows; ++y) {
      float* z = depth_m_.ptr<float>(y);
      float* v = valid_.ptr<float>(y);
      for (int x = 0; x < cols; ++x) {
        z[x] = float(depth_at(frame.depth, y, x));
        v[x] = z[x] > 0 ? 1.0f : 0.0f;
      }
    }
    const cv::Size window(2 * dp.smoothing_px + 1, 2 * dp.smoothing_px + 1);
    cv::boxFilter(depth_m_, depth_sum_, CV_32F, window, cv::Point(-1, -1), true, cv::BORDER_CONSTANT);
    cv::boxFilter(valid_, valid_sum_, CV_32F, window, cv::Point(-1, -1), true, cv::BORDER_CONSTANT);
    for (int y = 0; y < rows; ++y) {
      float* z = depth_m_.ptr<float>(y);
      const float* sum = depth_sum_.ptr<float>(y);
      const float* count = valid_sum_.ptr<float>(y);
      for (int x = 0; x < cols; ++x) z[x] = count[x] >= 0.5f ? sum[x] / count[x] : 0.0f;
    }
    depth = &depth_m_;
  }
  // The support plane: RANSAC over a grid of pixels, then least squares on its inliers.
  samples_.clear();
  for (int y = 0; y < rows; y += dp.stride_px)
    for (int x = 0; x < cols; x += dp.stride_px)
      if (const double z = depth_at(*depth, y, x); z > 0.0) samples_.push_back(k.deproject(x, y, z));
  mask_.setTo(0);
  plane_.reset();
  if (samples_.size() < 3) return;
  std::mt19937_64 rng(dp.seed);
  std::uniform_int_distribution<std::size_t> pick(0, samples_.size() - 1);
  Eigen::Vector4d best(0, 0, 0, 0);
  std::size_t best_inliers = 0;
  for (int it = 0; it < dp.iterations; ++it) {
    const Eigen::Vector3d &a = samples_[pick(rng)], &b = samples_[pick(rng)], &c = samples_[pick(rng)];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-12) continue;
    n.normalize();
    const double d = -n.dot(a);
    std::size_t inliers = 0;
    for (const auto& p : samples_) inliers += std::abs(n.dot(p) + d) <= dp.inlier_m;
    if (inliers > best_inliers) {
      best_inliers = inliers;
      best << n, d;
    }
  }
  if (best_inliers < 3) return;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::size_t count = 0;
  for (const auto& p : samples_)
    if (std::abs(best.head<3>().dot(p) + best[3]) <= dp.inlier_m) mean += p, ++count;
  mean /= double(count);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : samples_)
    if (std::abs(best.head<3>().dot(p) + best[3]) <= dp.inlier_m) cov += (p - mean) * (p - mean).transpose();
  Eigen::Vector3d n = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
  double d = -n.dot(mean);
  if (d < 0) n = -n, d = -d;  // the camera (the origin) on the positive side
  plane_ = Eigen::Vector4d(n.x(), n.y(), n.z(), d);
  for (int y = 0; y < rows; ++y) {
    std::uint8_t* m = mask_.ptr<std::uint8_t>(y);
    for (int x = 0; x < cols; ++x) {
      const double z = depth_at(*depth, y, x);
      if (z <= 0.0) continue;
      const double h = n.dot(k.deproject(x, y, z)) + d;
      m[x] = h >= dp.min_height_m && h <= dp.max_height_m ? 255 : 0;
    }
  }
}

void ImageSegmenter::make_mask(const Frame& frame) {
  const cv::Mat& bgr = frame.bgr;
  const int rows = bgr.rows, cols = bgr.cols;
  mask_.create(rows, cols, CV_8UC1);
  switch (params_.method) {
    case SegmentationMethod::depth: {
      make_depth_mask(frame);
      break;
    }
    case SegmentationMethod::rgb_subtraction: {
      // One pass: saturating difference of two layers, then the band as a 256-entry table.
      std::array<std::uint8_t, 256> lut{};
      for (int d = 0; d < 256; ++d) lut[d] = in_band(d, params_.rgb.lo, params_.rgb.hi, params_.rgb.band) ? 255 : 0;
      const int plus = channel_offset(params_.rgb.plus), minus = channel_offset(params_.rgb.minus);
      for (int y = 0; y < rows; ++y) {
        const std::uint8_t* p = bgr.ptr<std::uint8_t>(y);
        std::uint8_t* m = mask_.ptr<std::uint8_t>(y);
        for (int x = 0; x < cols; ++x, p += 3) {
          const int d = int(p[plus]) - int(p[minus]);
          m[x] = lut[d > 0 ? d : 0];
        }
      }
      break;
    }
    case SegmentationMethod::hsv_hue: {
      // OpenCV's 8-bit hue is in 2-degree steps (0..179); each step is tested at its degree value.
      cv::cvtColor(bgr, hsv_, cv::COLOR_BGR2HSV);
      const auto& h = params_.hsv;
      std::array<std::uint8_t, 256> hue_lut{}, s_lut{}, v_lut{};
      for (int k = 0; k < 256; ++k) {
        const double deg = 2.0 * k;
        const bool inside = h.lo_deg <= h.hi_deg ? (deg >= h.lo_deg && deg <= h.hi_deg) : (deg >= h.lo_deg || deg <= h.hi_deg);
        hue_lut[k] = (h.band == Band::pass ? inside : !inside) ? 255 : 0;
        s_lut[k] = k >= h.min_saturation ? 255 : 0;
        v_lut[k] = k >= h.min_value ? 255 : 0;
      }
      for (int y = 0; y < rows; ++y) {
        const std::uint8_t* p = hsv_.ptr<std::uint8_t>(y);
        std::uint8_t* m = mask_.ptr<std::uint8_t>(y);
        for (int x = 0; x < cols; ++x, p += 3) m[x] = hue_lut[p[0]] & s_lut[p[1]] & v_lut[p[2]];
      }
      break;
    }
    case SegmentationMethod::canny: {
      // One grey image, or each colour channel in turn with their edges joined.
      for (int channel = 0; channel < (params_.canny.colour ? 3 : 1); ++channel) {
        if (params_.canny.colour) cv::extractChannel(bgr, gray_, channel);
        else cv::cvtColor(bgr, gray_, cv::COLOR_BGR2GRAY);
        // The blur goes to work_ (free until the morphology), not in place: an in-place filter copies its source.
        const cv::Mat* edges_of = &gray_;
        if (params_.canny.blur_sigma_px > 0.0) {
          cv::GaussianBlur(gray_, work_, cv::Size(0, 0), params_.canny.blur_sigma_px);
          edges_of = &work_;
        }
        cv::Canny(*edges_of, channel == 0 ? mask_ : edges_, params_.canny.low_threshold, params_.canny.high_threshold,
                  params_.canny.aperture);
        if (channel > 0) cv::bitwise_or(mask_, edges_, mask_);
      }
      break;
    }
  }
  if (params_.morphology != Morphology::none) close_or_open(bgr.size());
  if (params_.method == SegmentationMethod::depth && params_.depth.colour_outline_px > 0) outline_by_colour(bgr);
}

void ImageSegmenter::close_or_open(cv::Size size) {
  // The structuring element is a percentage of the image's width and height (thesis 4.1.1).
  if (kernel_for_ != size || kernel_.empty()) {
    kernel_ = cv::getStructuringElement(cv::MORPH_RECT, detail::kernel_size(params_, size));
    kernel_for_ = size;
  }
  if (kernel_.rows == 1 && kernel_.cols == 1) return;  // a 1-pixel element changes nothing
  cv::morphologyEx(mask_, work_, params_.morphology == Morphology::closing ? cv::MORPH_CLOSE : cv::MORPH_OPEN, kernel_);
  std::swap(mask_, work_);
}

void ImageSegmenter::outline_by_colour(const cv::Mat& bgr) {
  const int r = params_.depth.colour_outline_px;
  const int n = cv::connectedComponentsWithStats(mask_, labels_, stats_, centroids_, 8, CV_32S);
  const cv::Rect image(0, 0, bgr.cols, bgr.rows);
  const cv::Mat square3 = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
  const cv::Mat within = cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * r + 1, 2 * r + 1});
  const cv::Mat beyond = cv::getStructuringElement(cv::MORPH_ELLIPSE, {4 * r + 1, 4 * r + 1});
  for (int l = 1; l < n; ++l) {
    if (stats_.at<int>(l, cv::CC_STAT_AREA) < params_.min_area_px) continue;
    const cv::Rect box(stats_.at<int>(l, cv::CC_STAT_LEFT), stats_.at<int>(l, cv::CC_STAT_TOP),
                       stats_.at<int>(l, cv::CC_STAT_WIDTH), stats_.at<int>(l, cv::CC_STAT_HEIGHT));
    const cv::Rect roi = (box + cv::Size(4 * r + 2, 4 * r + 2) - cv::Point(2 * r + 1, 2 * r + 1)) & image;
    const cv::Mat labels = labels_(roi), colours = bgr(roi);
    cv::compare(labels, l, object_, cv::CMP_EQ);
    cv::dilate(object_, near_, within);  // where the outline may move
    cv::dilate(object_, far_, beyond);
    // The object's colour (its pixels at least one in, away from the blurred edge) and the plane's around it
    // (between r and 2r out, no object's).
    cv::erode(object_, grown_, square3);
    const cv::Scalar inside = cv::mean(colours, cv::countNonZero(grown_) > 0 ? grown_ : object_);
    cv::compare(labels, 0, allowed_, cv::CMP_EQ);
    cv::bitwise_and(far_, allowed_, far_);
    far_.setTo(0, near_);
    if (cv::countNonZero(far_) == 0) continue;
    const cv::Scalar around = cv::mean(colours, far_);
    // Pixels near the outline, of no other object and not touching one, nearer the object's colour than the
    // plane's.
    cv::compare(labels, 0, grown_, cv::CMP_NE);
    grown_.setTo(0, object_);  // the other objects
    cv::dilate(grown_, grown_, square3);
    near_.setTo(0, grown_);
    for (int y = 0; y < roi.height; ++y) {
      const std::uint8_t* c = colours.ptr<std::uint8_t>(y);
      const std::uint8_t* nr = near_.ptr<std::uint8_t>(y);
      std::uint8_t* a = allowed_.ptr<std::uint8_t>(y);
      for (int x = 0; x < roi.width; ++x, c += 3) {
        double d_in = 0.0, d_out = 0.0;
        for (int k = 0; k < 3; ++k) {
          d_in += (c[k] - inside[k]) * (c[k] - inside[k]);
          d_out += (c[k] - around[k]) * (c[k] - around[k]);
        }
        a[x] = nr[x] && d_in < d_out ? 255 : 0;  // near_ holds no other object's pixel
      }
    }
    // Grown from the object's depth pixels of its colour through pixels of its colour; pixels of the depth
    // outline of the plane's colour (flying pixels, the smoothing's spill) are left out unless reached.
    cv::bitwise_and(object_, allowed_, grown_);
    for (int it = 0; it < 2 * r + 1; ++it) {
      cv::dilate(grown_, object_, square3);
      cv::bitwise_and(object_, allowed_, grown_);
    }
    // The object's pixels become the grown ones; the plane's pixels it grew into join it (another object's
    // growth into them stays).
    cv::Mat m = mask_(roi);
    for (int y = 0; y < roi.height; ++y) {
      const std::int32_t* lab = labels.ptr<std::int32_t>(y);
      const std::uint8_t* g = grown_.ptr<std::uint8_t>(y);
      std::uint8_t* out = m.ptr<std::uint8_t>(y);
      for (int x = 0; x < roi.width; ++x)
        if (lab[x] == l) out[x] = g[x];
        else if (lab[x] == 0 && g[x]) out[x] = 255;
    }
  }
}

void ImageSegmenter::segment(const Frame& frame, ImageSegmentation& out) {
  const cv::Mat& bgr = frame.bgr;
  if (bgr.empty()) throw InputError(fmt::format("segmentation: the image from '{}' is empty", frame.source));
  if (bgr.type() != CV_8UC3)
    throw InputError(fmt::format("segmentation: the image from '{}' has type {}; expected CV_8UC3 (BGR)",
                                 frame.source, cv::typeToString(bgr.type())));
  const bool has_depth = !frame.depth.empty();
  if (has_depth) {
    if (frame.depth.size() != bgr.size())
      throw InputError(fmt::format("segmentation: depth image {}x{} does not match the colour image {}x{}",
                                   frame.depth.cols, frame.depth.rows, bgr.cols, bgr.rows));
    if (frame.depth.type() != CV_32FC1 && frame.depth.type() != CV_16UC1)
      throw InputError(fmt::format("segmentation: depth image type {} must be CV_32FC1 (m) or CV_16UC1 (mm)",
                                   cv::typeToString(frame.depth.type())));
  }
  if (frame.intrinsics) frame.intrinsics->validate();

  make_mask(frame);
  out.width = bgr.cols;
  out.height = bgr.rows;
  out.gaze.reset();
  out.open_contours = 0;

  // contours_ is not cleared: findContours resizes it and each contour in it, so their buffers are reused.
  cv::findContours(mask_, contours_, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  region_.create(bgr.size(), CV_8UC1);
  ColorAccumulator color(params_.hue_statistics, params_.grey_chroma);
  const bool edges = params_.method == SegmentationMethod::canny;
  // The objects of the previous frame are overwritten in place (their contour and feature buffers reused), and
  // the ones left over erased at the end.
  std::size_t kept = 0;

  for (std::size_t i = 0; i < contours_.size(); ++i) {
    const cv::Rect r = cv::boundingRect(contours_[i]);
    if (double(r.area()) < params_.min_area_px) continue;  // an upper bound of the pixel count
    // The object's pixels: its contour filled into a scratch region of the bounding box, the contour itself
    // marked 128. Canny's edge pixels straddle the boundary, so they weigh one half and give no colour.
    // drawContours is given this one contour (a header on its points, no copy): given all of them and an
    // index, it builds a header for every contour of the frame on each call.
    const std::array<cv::Mat, 1> one{cv::Mat(contours_[i])};
    cv::Mat roi = region_(r);
    roi.setTo(0);
    cv::drawContours(roi, one, 0, cv::Scalar(255), cv::FILLED, cv::LINE_8, cv::noArray(), 0, -r.tl());
    if (edges) cv::drawContours(roi, one, 0, cv::Scalar(128), 1, cv::LINE_8, cv::noArray(), 0, -r.tl());
    color.reset();
    double weight = 0.0, sum_u = 0.0, sum_v = 0.0;
    depths_.clear();
    for (int y = 0; y < r.height; ++y) {
      const std::uint8_t* m = roi.ptr<std::uint8_t>(y);
      const std::uint8_t* p = bgr.ptr<std::uint8_t>(r.y + y) + 3 * r.x;
      // Runs of equal labels: the filled pixels (255) count 1 and give their colours in one call per run; the
      // edge pixels (128) count one half. Counts and sums of x are integers, so the weights below are the exact
      // sums of 1 and 0.5 they were when added one pixel at a time.
      std::int64_t inner = 0, inner_x = 0, ring = 0, ring_x = 0;
      for (int x = 0; x < r.width;) {
        const std::uint8_t label = m[x];
        if (!label) {
          ++x;
          continue;
        }
        int end = x + 1;
        while (end < r.width && m[end] == label) ++end;
        const std::int64_t len = end - x, run_x = (std::int64_t(x) + end - 1) * len / 2;
        if (label == 255) {
          inner += len;
          inner_x += run_x;
          color.add_bgr(p + 3 * x, std::size_t(len));
        } else {
          ring += len;
          ring_x += run_x;
        }
        x = end;
      }
      const double row_w = double(inner) + 0.5 * double(ring), row_u = double(inner_x) + 0.5 * double(ring_x);
      weight += row_w;
      sum_u += row_u + row_w * r.x;
      sum_v += row_w * (r.y + y);
      if (has_depth && row_w > 0.0) {
        for (int x = 0; x < r.width; ++x) {
          if (!m[x]) continue;
          const float d = frame.depth.type() == CV_32FC1 ? frame.depth.at<float>(r.y + y, r.x + x)
                                                          : 0.001f * frame.depth.at<std::uint16_t>(r.y + y, r.x + x);
          if (std::isfinite(d) && d > 0.0f) depths_.push_back(d);
        }
      }
    }
    const double area = weight;
    if (area < params_.min_area_px || area == 0.0) continue;
    if (edges && color.count() == 0) {  // an open edge: it encloses nothing
      ++out.open_contours;
      continue;
    }

    if (kept == out.objects.size()) out.objects.emplace_back();
    ImageObject& obj = out.objects[kept++];
    obj.features.resize(kImageFeatureCount);
    const cv::Point2d centroid(sum_u / area, sum_v / area);
    obj.box = contour_geometry(contours_[i], area, centroid,
                               edges ? ContourPlacement::edge_pixels : ContourPlacement::inner_pixels, obj.features);
    put_color(color.finish(), obj.features);
    obj.contour.assign(contours_[i].begin(), contours_[i].end());
    obj.pixel = {centroid.x, centroid.y};
    obj.touches_border = detail::touches_border(r, bgr.size());
    obj.depth_m.reset();
    obj.metric_area_m2.reset();
    obj.camera.reset();
    obj.robot.reset();
    if (!depths_.empty()) {
      auto mid = depths_.begin() + static_cast<std::ptrdiff_t>(depths_.size() / 2);
      std::nth_element(depths_.begin(), mid, depths_.end());
      obj.depth_m = *mid;
      if (frame.intrinsics) {
        obj.camera = frame.intrinsics->deproject(centroid.x, centroid.y, *obj.depth_m);
        obj.metric_area_m2 = area * *obj.depth_m * *obj.depth_m / (frame.intrinsics->fx * frame.intrinsics->fy);
        if (frame.robot_from_camera) obj.robot = *frame.robot_from_camera * *obj.camera;
      }
    }
  }
  out.objects.erase(out.objects.begin() + static_cast<std::ptrdiff_t>(kept), out.objects.end());

  detail::order_and_gaze(out, params_.max_objects);
}

namespace detail {

cv::Size kernel_size(const SegmentationParams& params, cv::Size image) {
  auto odd = [&](int extent) {
    return 2 * int(std::lround(std::max(0.0, params.kernel_percent / 100.0 * extent - 1.0) / 2.0)) + 1;
  };
  return {odd(image.width), odd(image.height)};
}

void order_and_gaze(ImageSegmentation& seg, std::size_t max_objects) {
  std::sort(seg.objects.begin(), seg.objects.end(), [](const ImageObject& a, const ImageObject& b) {
    if (a.features[kArea] != b.features[kArea]) return a.features[kArea] > b.features[kArea];
    if (a.pixel.y() != b.pixel.y()) return a.pixel.y() < b.pixel.y();
    return a.pixel.x() < b.pixel.x();
  });
  if (max_objects > 0 && seg.objects.size() > max_objects) seg.objects.resize(max_objects);
  const Eigen::Vector2d centre(0.5 * (seg.width - 1), 0.5 * (seg.height - 1));
  seg.gaze.reset();
  double best = 0.0;
  for (std::size_t k = 0; k < seg.objects.size(); ++k) {
    const double d = (seg.objects[k].pixel - centre).squaredNorm();
    if (!seg.gaze || d < best) {
      seg.gaze = k;
      best = d;
    }
  }
}

}  // namespace detail

// ---- output --------------------------------------------------------------------------------------------------

namespace {
nlohmann::json vec_json(const Eigen::Ref<const Eigen::VectorXd>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}
}  // namespace

features::FeatureSchema object_feature_schema(int width, int height) {
  std::vector<features::FeatureDef> defs = image_feature_schema(width, height).defs();
  defs.push_back({fn::metric_area, "m^2", 0.0, 0.01, false});
  return features::FeatureSchema(std::move(defs));
}

std::vector<std::string> object_feature_subset(const features::FeatureSchema& store_schema) {
  const features::FeatureSchema all = object_feature_schema(64, 48);
  std::vector<std::string> names;
  if (store_schema.empty()) {
    for (const auto& d : all.defs()) names.push_back(d.name);
    return names;
  }
  for (const auto& d : store_schema.defs()) {
    if (!all.index_of(d.name))
      throw InputError(fmt::format(
          "the store's feature '{}' is not an object feature of images: this store was not taught from a camera (its "
          "schema: 'ris schema'); use another --db",
          d.name));
    names.push_back(d.name);
  }
  return names;
}

Eigen::VectorXd object_features(const ImageSegmentation& seg, std::size_t k, const std::vector<std::string>& names) {
  if (k >= seg.objects.size())
    throw InputError(fmt::format("object_features: object {} of a segmentation with {} objects", k, seg.objects.size()));
  const ImageObject& o = seg.objects[k];
  const features::FeatureSchema schema = object_feature_schema(std::max(1, seg.width), std::max(1, seg.height));
  Eigen::VectorXd all(static_cast<Eigen::Index>(schema.size()));
  all.head(kImageFeatureCount) = o.features;
  const bool wants_area = std::find(names.begin(), names.end(), fn::metric_area) != names.end();
  if (wants_area && !o.metric_area_m2)
    throw InputError(fmt::format("object_features: '{}' needs the object's depth and the camera intrinsics; object {} "
                                 "was seen without them",
                                 fn::metric_area, k));
  all[kImageFeatureCount] = o.metric_area_m2.value_or(0.0);
  return schema.select(all, names);
}

bool has_features(const ImageSegmentation& seg, std::size_t k, const std::vector<std::string>& names) {
  assert(k < seg.objects.size());
  return seg.objects[k].metric_area_m2 || std::find(names.begin(), names.end(), fn::metric_area) == names.end();
}

std::vector<features::SceneObject> scene_objects(const ImageSegmentation& seg, const std::vector<std::string>& names,
                                                 bool need_position, std::vector<std::size_t>* kept) {
  object_feature_schema(64, 48).select(names);  // names an unknown feature, even in an empty scene
  std::vector<features::SceneObject> scene;
  if (kept) kept->clear();
  for (std::size_t k = 0; k < seg.objects.size(); ++k) {
    if ((need_position && !seg.objects[k].robot) || !has_features(seg, k, names)) continue;
    scene.push_back({fmt::format("#{}", k), object_features(seg, k, names), seg.objects[k].robot});
    if (kept) kept->push_back(k);
  }
  return scene;
}

nlohmann::json to_json(const ImageSegmentation& seg) {
  nlohmann::json objects = nlohmann::json::array();
  const auto& names = image_feature_names();
  for (std::size_t k = 0; k < seg.objects.size(); ++k) {
    const ImageObject& o = seg.objects[k];
    nlohmann::json features = nlohmann::json::object();
    for (std::size_t i = 0; i < names.size(); ++i) features[names[i]] = o.features[static_cast<Eigen::Index>(i)];
    nlohmann::json j = {{"index", k},
                        {"features", features},
                        {"pixel", vec_json(o.pixel)},
                        {"touches_border", o.touches_border},
                        {"gaze", seg.gaze && *seg.gaze == k},
                        {"box", {{"center", {o.box.center.x, o.box.center.y}},
                                 {"size", {o.box.size.width, o.box.size.height}},
                                 {"angle_deg", o.box.angle}}}};
    if (o.depth_m) j["depth_m"] = *o.depth_m;
    if (o.metric_area_m2) j["metric_area_m2"] = *o.metric_area_m2;
    if (o.camera) j["camera"] = vec_json(*o.camera);
    if (o.robot) j["robot"] = vec_json(*o.robot);
    objects.push_back(std::move(j));
  }
  nlohmann::json out = {{"width", seg.width}, {"height", seg.height}, {"objects", objects}};
  out["gaze"] = seg.gaze ? nlohmann::json(*seg.gaze) : nlohmann::json(nullptr);
  out["open_contours"] = seg.open_contours;
  return out;
}

namespace {

void check_file(const std::string& path, const char* what) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(fmt::format("{} '{}' does not exist", what, path));
  if (std::filesystem::is_directory(path, ec)) throw InputError(fmt::format("{} '{}' is a directory", what, path));
}

cv::Mat read_image_as(const std::string& path, int flags, const char* what) {
  check_file(path, what);
  cv::Mat img;
  try {
    img = cv::imread(path, flags);
  } catch (const cv::Exception& e) {
    throw InputError(fmt::format("{} '{}' could not be decoded: {}", what, path, e.what()));
  }
  if (img.empty())
    throw InputError(fmt::format("{} '{}' is empty or not an image format OpenCV can read", what, path));
  return img;
}

// A 4-channel (BGRA) or 2-channel (grey, alpha) image of 8 or 16 bits over kAlphaBackground, into `out` as
// CV_8UC3.
void composite_over_background(const cv::Mat& image, cv::Mat& out) {
  const double full = image.depth() == CV_16U ? 65535.0 : 255.0;
  out.create(image.size(), CV_8UC3);
  const int channels = image.channels();
  for (int y = 0; y < image.rows; ++y) {
    std::uint8_t* o = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < image.cols; ++x, o += 3) {
      double v[4];
      for (int c = 0; c < channels; ++c)
        v[c] = image.depth() == CV_16U ? image.ptr<std::uint16_t>(y)[channels * x + c] : image.ptr<std::uint8_t>(y)[channels * x + c];
      const double a = v[channels - 1] / full;
      for (int c = 0; c < 3; ++c) {
        const double colour = (channels == 2 ? v[0] : v[c]) * 255.0 / full;
        o[c] = cv::saturate_cast<std::uint8_t>(a * colour + (1.0 - a) * kAlphaBackground);
      }
    }
  }
}

// Reads from a file...
struct StreamReader {
  std::ifstream& in;
  bool read(char* dst, std::size_t n) { return bool(in.read(dst, std::streamsize(n))); }
  void skip(std::size_t n) { in.seekg(std::streamoff(n), std::ios::cur); }
};
// ... or from its bytes in memory.
struct MemoryReader {
  const std::uint8_t* data;
  std::size_t size, pos = 0;
  bool read(char* dst, std::size_t n) {
    if (n > size - pos) return false;
    std::memcpy(dst, data + pos, n);
    pos += n;
    return true;
  }
  void skip(std::size_t n) { pos = n > size - pos ? size : pos + n; }
};

enum class Container { png, tiff, webp, other };

// Whether an image may hold transparency (may_have_alpha()), from its first 8 bytes and, for a PNG, its chunks
// up to the image data.
template <class Reader>
bool sniff_alpha(Reader& in, Container& container) {
  char head[8] = {};
  container = Container::other;
  if (!in.read(head, 8)) return false;
  if (std::memcmp(head, "\x89PNG\r\n\x1a\n", 8) == 0) {
    container = Container::png;
    // Chunks until the image data: IHDR's colour type, or a tRNS chunk (transparency of a palette or a colour).
    for (int chunk = 0; chunk < 64; ++chunk) {
      unsigned char header[8];
      if (!in.read(reinterpret_cast<char*>(header), 8)) return false;
      const std::uint32_t length = (std::uint32_t{header[0]} << 24) | (std::uint32_t{header[1]} << 16) |
                                   (std::uint32_t{header[2]} << 8) | header[3];
      const std::string type(reinterpret_cast<const char*>(header) + 4, 4);
      if (type == "IHDR") {
        char ihdr[13];
        if (length < 13 || !in.read(ihdr, 13)) return false;
        if (ihdr[9] == 4 || ihdr[9] == 6) return true;
        in.skip(std::size_t(length) - 13 + 4);
        continue;
      }
      if (type == "tRNS") return true;
      if (type == "IDAT" || type == "IEND") return false;
      in.skip(std::size_t(length) + 4);  // the data and its CRC
    }
    return false;
  }
  if (std::memcmp(head, "II*\0", 4) == 0 || std::memcmp(head, "MM\0*", 4) == 0) container = Container::tiff;
  else if (std::memcmp(head, "RIFF", 4) == 0) container = Container::webp;
  return container != Container::other;
}

// A classic TIFF whose first image has 1 or 3 samples per pixel: OpenCV decodes it to 1 or 3 channels, so it
// has no alpha to composite (BigTIFF and anything unexpected: false, i.e. "decode with alpha to find out").
bool tiff_without_alpha(const std::uint8_t* d, std::size_t n) {
  if (n < 8) return false;
  const bool le = d[0] == 'I';
  const auto u16 = [&](std::size_t o) -> std::uint32_t {
    return le ? std::uint32_t(d[o]) | std::uint32_t(d[o + 1]) << 8 : std::uint32_t(d[o]) << 8 | std::uint32_t(d[o + 1]);
  };
  const auto u32 = [&](std::size_t o) -> std::uint32_t { return le ? u16(o) | u16(o + 2) << 16 : u16(o) << 16 | u16(o + 2); };
  if (u16(2) != 42) return false;
  const std::size_t ifd = u32(4);
  if (ifd > n || n - ifd < 2) return false;
  const std::size_t entries = u16(ifd);
  if ((n - ifd - 2) / 12 < entries) return false;
  std::uint32_t samples = 1;  // the default; OpenCV assumes 1 or 3 without the tag
  for (std::size_t e = 0; e < entries; ++e) {
    const std::size_t o = ifd + 2 + 12 * e;
    if (u16(o) != 277) continue;                              // SamplesPerPixel
    if (u16(o + 2) != 3 || u32(o + 4) != 1) return false;     // one SHORT
    samples = u16(o + 8);
  }
  return samples == 1 || samples == 3;
}

// A WebP file that libwebp reports without alpha (a lossy "VP8 " image, a lossless one without its alpha bit,
// or an extended one without its alpha and animation flags).
bool webp_without_alpha(const std::uint8_t* d, std::size_t n) {
  if (n < 21 || std::memcmp(d + 8, "WEBP", 4) != 0) return false;
  const char* chunk = reinterpret_cast<const char*>(d) + 12;
  if (std::memcmp(chunk, "VP8 ", 4) == 0) return true;
  if (std::memcmp(chunk, "VP8L", 4) == 0) return n >= 25 && d[20] == 0x2f && ((d[24] >> 4) & 1) == 0;
  if (std::memcmp(chunk, "VP8X", 4) == 0) return (d[20] & 0x12) == 0;
  return false;
}

// Decodes `bytes` (a whole file) with `flags` into a new image from frame_allocator().
cv::Mat decode(const std::vector<std::uint8_t>& bytes, int flags, const std::string& path) {
  cv::Mat img;
  img.allocator = detail::frame_allocator();
  try {
    // A failed decode leaves `img` empty (imdecode only fills it once the header was read).
    cv::imdecode(cv::Mat(1, int(bytes.size()), CV_8UC1, const_cast<std::uint8_t*>(bytes.data())), flags, &img);
  } catch (const cv::Exception& e) {
    throw InputError(fmt::format("image '{}' could not be decoded: {}", path, e.what()));
  }
  if (img.empty()) throw InputError(fmt::format("image '{}' is empty or not an image format OpenCV can read", path));
  return img;
}

// Keeps the buffers of released images for the next images of the same byte size (see frame_allocator()).
class FrameAllocator final : public cv::MatAllocator {
 public:
  cv::UMatData* allocate(int dims, const int* sizes, int type, void* data0, std::size_t* step, cv::AccessFlag flags,
                         cv::UMatUsageFlags usage) const override {
    if (data0) return cv::Mat::getStdAllocator()->allocate(dims, sizes, type, data0, step, flags, usage);
    std::size_t total = CV_ELEM_SIZE(type);  // continuous rows, as OpenCV's own allocator lays them out
    for (int i = dims - 1; i >= 0; --i) {
      if (step) step[i] = total;
      total *= std::size_t(sizes[i]);
    }
    void* data = take(total);
    if (!data) data = cv::fastMalloc(total);
    auto* u = new cv::UMatData(this);
    u->data = u->origdata = static_cast<uchar*>(data);
    u->size = total;
    return u;
  }
  bool allocate(cv::UMatData* u, cv::AccessFlag, cv::UMatUsageFlags) const override { return u != nullptr; }
  void deallocate(cv::UMatData* u) const override {
    if (!u) return;
    CV_Assert(u->urefcount == 0 && u->refcount == 0);
    if (!(u->flags & cv::UMatData::USER_ALLOCATED)) keep(u->origdata, u->size);
    delete u;
  }

 private:
  static constexpr std::size_t kMaxBuffers = 4, kMaxBytes = std::size_t(64) << 20;
  // The buffer of this size released last (the one most likely still in the cache), or null.
  void* take(std::size_t bytes) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = free_.rbegin(); it != free_.rend(); ++it)
      if (it->first == bytes) {
        void* p = it->second;
        free_bytes_ -= bytes;
        free_.erase(std::next(it).base());
        return p;
      }
    return nullptr;
  }
  void keep(void* p, std::size_t bytes) const {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (free_.size() < kMaxBuffers && free_bytes_ + bytes <= kMaxBytes) {
        free_.emplace_back(bytes, p);
        free_bytes_ += bytes;
        return;
      }
    }
    cv::fastFree(p);
  }
  mutable std::mutex mutex_;
  mutable std::vector<std::pair<std::size_t, void*>> free_;
  mutable std::size_t free_bytes_ = 0;
};

}  // namespace

namespace detail {

cv::MatAllocator* frame_allocator() {
  static FrameAllocator* const allocator = new FrameAllocator();  // never destroyed: images may outlive statics
  return allocator;
}

void read_file(const std::string& path, std::vector<std::uint8_t>& bytes, const char* what) {
  check_file(path, what);
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(fmt::format("{} '{}' cannot be opened for reading", what, path));
  const std::streamoff size = in.tellg();
  if (size < 0) throw InputError(fmt::format("{} '{}' cannot be read", what, path));
  if (size >= std::streamoff(std::numeric_limits<int>::max()))
    throw InputError(fmt::format("{} '{}' is too large ({} bytes) to decode", what, path, size));
  bytes.resize(std::size_t(size));
  in.seekg(0);
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), size))
    throw InputError(fmt::format("{} '{}' cannot be read", what, path));
}

void read_image_into(const std::string& path, cv::Mat& out, std::vector<std::uint8_t>& bytes) {
  out.release();  // its buffer back to frame_allocator() (when nobody else holds it) for the image read now
  read_file(path, bytes, "image");
  if (bytes.empty()) throw InputError(fmt::format("image '{}' is empty or not an image format OpenCV can read", path));
  MemoryReader in{bytes.data(), bytes.size()};
  Container container = Container::other;
  bool alpha = sniff_alpha(in, container);
  if (alpha && container == Container::tiff) alpha = !tiff_without_alpha(bytes.data(), bytes.size());
  if (alpha && container == Container::webp) alpha = !webp_without_alpha(bytes.data(), bytes.size());
  if (alpha) {
    const cv::Mat image = decode(bytes, cv::IMREAD_UNCHANGED, path);
    if (image.channels() == 4 || image.channels() == 2) {
      out.allocator = frame_allocator();
      composite_over_background(image, out);
      return;
    }
  }
  out = decode(bytes, cv::IMREAD_COLOR, path);
}

}  // namespace detail

bool may_have_alpha(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  StreamReader in{file};
  Container container = Container::other;
  return sniff_alpha(in, container);
}

cv::Mat read_image(const std::string& path) {
  cv::Mat out;
  std::vector<std::uint8_t> bytes;
  detail::read_image_into(path, out, bytes);
  return out;
}

cv::Mat read_depth_image(const std::string& path) {
  cv::Mat depth = read_image_as(path, cv::IMREAD_ANYDEPTH, "depth image");
  if (depth.type() != CV_16UC1 && depth.type() != CV_32FC1)
    throw InputError(fmt::format("depth image '{}' has {} bits per sample: expected 16-bit millimetres or 32-bit float "
                                 "metres",
                                 path, 8 * int(depth.elemSize1())));
  return depth;
}

}  // namespace ris::vision
