// Synthetic camera images with known geometry, for the vision tests and benchmarks: flat-coloured discs and
// rotated rectangles rasterized exactly (sub-pixel centres and angles) on a flat background.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "ris/vision/image_segmentation.h"

namespace ris::test {

/// Sets every pixel whose centre satisfies `inside(u, v)` within the box [u0, u1] × [v0, v1] (clipped).
template <class Inside>
void fill_exact(cv::Mat& img, double u0, double v0, double u1, double v1, const cv::Scalar& bgr, Inside inside) {
  const cv::Vec3b c(static_cast<uchar>(bgr[0]), static_cast<uchar>(bgr[1]), static_cast<uchar>(bgr[2]));
  const int x0 = std::max(0, static_cast<int>(std::floor(u0))), x1 = std::min(img.cols - 1, static_cast<int>(std::ceil(u1)));
  const int y0 = std::max(0, static_cast<int>(std::floor(v0))), y1 = std::min(img.rows - 1, static_cast<int>(std::ceil(v1)));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (inside(double(x), double(y))) img.at<cv::Vec3b>(y, x) = c;
}

/// A filled disc of radius r [px] centred at (cx, cy) [px], rasterized exactly: a pixel belongs to it when its
/// centre does, so the pixel count tends to πr². Colour in BGR.
inline void draw_disc(cv::Mat& img, double cx, double cy, double r, const cv::Scalar& bgr) {
  fill_exact(img, cx - r, cy - r, cx + r, cy + r, bgr,
             [&](double u, double v) { return (u - cx) * (u - cx) + (v - cy) * (v - cy) <= r * r; });
}

/// A filled rectangle of side lengths (a, b) [px], centred at (cx, cy), its side a rotated `angle_deg`
/// counter-clockwise on screen from the +u axis; rasterized exactly like draw_disc().
inline void draw_rect(cv::Mat& img, double cx, double cy, double a, double b, double angle_deg, const cv::Scalar& bgr) {
  const double t = angle_deg * std::numbers::pi / 180.0;
  const double ux = std::cos(t), uy = -std::sin(t);  // screen CCW: v grows downwards
  const double half = 0.5 * std::hypot(a, b);
  fill_exact(img, cx - half, cy - half, cx + half, cy + half, bgr, [&](double u, double v) {
    const double along = (u - cx) * ux + (v - cy) * uy, across = -(u - cx) * uy + (v - cy) * ux;
    return std::abs(along) <= 0.5 * a && std::abs(across) <= 0.5 * b;
  });
}

/// Parameters that segment the blue objects of these images (BGR 200..210, 80..90, 30..40 on a light
/// background) with `method`: the default B − G band for rgb, hue 190–250° with a saturation guard for hsv.
inline vision::SegmentationParams blue_object_params(vision::SegmentationMethod method) {
  vision::SegmentationParams p;
  p.method = method;
  p.hsv.lo_deg = 190;
  p.hsv.hi_deg = 250;
  p.hsv.min_saturation = 60;
  return p;
}

/// A 640×480 frame on a grey-white table with six blue objects (three discs, three rectangles) that the default
/// RGB subtraction (B − G) segments: the benchmark and pipeline scene.
inline cv::Mat six_object_frame() {
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(200, 205, 210));
  const cv::Scalar blue(210, 90, 40);
  draw_disc(img, 100, 100, 40, blue);
  draw_disc(img, 320, 240, 55, blue);
  draw_disc(img, 540, 380, 30, blue);
  draw_rect(img, 500, 110, 120, 60, 30, blue);
  draw_rect(img, 140, 360, 90, 90, 10, blue);
  draw_rect(img, 330, 410, 150, 40, 75, blue);
  return img;
}

}  // namespace ris::test
