// The picture of a 3D segmentation (thesis Figure 4.3): objects blue, the gaze object red, the rest dimmed grey,
// the nearest point winning a pixel, a label per object, and the errors.
#include "ris/cloud/overlay.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "ris/cloud/segmentation.h"
#include "ris/cloud/synthetic_tabletop.h"
#include "ris/core/error.h"
#include "cloud_fixtures.h"
#include "support/test_util.h"

namespace ris::cloud {
namespace {

using vision::PinholeIntrinsics;

const cv::Vec3b kBackground(30, 30, 30);
const cv::Vec3b kBlue(200, 90, 30);  // BGR
const cv::Vec3b kRed(40, 40, 220);   // BGR

// A 64 × 48 camera with f = 100 px and its principal point at (32, 24).
const PinholeIntrinsics kSmall{100.0, 100.0, 32.0, 24.0};

// The point seen at pixel (u, v) at depth z, coloured (r, g, b).
pcl::PointXYZRGB seen_at(double u, double v, double z, std::uint8_t r = 0, std::uint8_t g = 0, std::uint8_t b = 0) {
  const Eigen::Vector3d p = kSmall.deproject(u, v, z);
  return pcl::PointXYZRGB(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()), r, g, b);
}

// An object of the segmentation: its index and its points, no label (centroid at depth 0 is not drawn).
CloudObject make_object(std::size_t index, pcl::Indices indices, Eigen::Vector3d centroid = Eigen::Vector3d::Zero()) {
  CloudObject o;
  o.index = index;
  o.points = indices.size();
  o.indices = std::move(indices);
  o.centroid = centroid;
  return o;
}

// The dimmed grey of a point that belongs to no object.
cv::Vec3b grey_of(const pcl::PointXYZRGB& p) {
  const int g = (p.r + p.g + p.b) / 6 + 40;
  return cv::Vec3b(static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(g));
}

int pixels_unlike(const cv::Mat& img, const cv::Vec3b& colour) {
  int n = 0;
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) n += img.at<cv::Vec3b>(v, u) != colour;
  return n;
}

// White label text: brighter in every channel than anything else drawn (the greys reach 167 at most).
bool bright(const cv::Vec3b& c) { return c[0] > 200 && c[1] > 200 && c[2] > 200; }

TEST(CloudOverlay, ObjectsBlueTheGazeObjectRedTheRestGreyOnADarkBackground) {
  ColorCloud cloud;
  cloud.push_back(seen_at(10, 10, 1.0, 90, 90, 90));     // 0: no object
  cloud.push_back(seen_at(20, 10, 1.0, 0, 255, 0));      // 1: object 0, at the gaze
  cloud.push_back(seen_at(30, 10, 1.0, 255, 0, 0));      // 2: object 1
  cloud.push_back(seen_at(40, 10, 1.5, 10, 20, 30));     // 3: object 1
  cloud.push_back(seen_at(50, 10, 1.0, 255, 255, 255));  // 4: no object, white
  cloud.push_back(seen_at(50, 20, 1.0, 0, 0, 0));        // 5: no object, black
  CloudSegmentation seg;
  seg.objects = {make_object(0, {1}), make_object(1, {2, 3})};
  seg.gaze_index = 0;

  const cv::Mat img = draw_cloud_overlay(cloud, seg, kSmall, 64, 48);
  ASSERT_EQ(img.type(), CV_8UC3);
  ASSERT_EQ(img.cols, 64);
  ASSERT_EQ(img.rows, 48);
  EXPECT_EQ(img.at<cv::Vec3b>(10, 10), cv::Vec3b(85, 85, 85));  // 270 / 6 + 40
  EXPECT_EQ(img.at<cv::Vec3b>(10, 20), kRed);
  EXPECT_EQ(img.at<cv::Vec3b>(10, 30), kBlue);
  EXPECT_EQ(img.at<cv::Vec3b>(10, 40), kBlue);
  EXPECT_EQ(img.at<cv::Vec3b>(10, 50), cv::Vec3b(167, 167, 167));  // 765 / 6 + 40
  EXPECT_EQ(img.at<cv::Vec3b>(20, 50), cv::Vec3b(40, 40, 40));
  EXPECT_EQ(pixels_unlike(img, kBackground), 6) << "only the six points are drawn";

  // Without a gaze object every object is blue.
  seg.gaze_index.reset();
  const cv::Mat no_gaze = draw_cloud_overlay(cloud, seg, kSmall, 64, 48);
  EXPECT_EQ(no_gaze.at<cv::Vec3b>(10, 20), kBlue);
  EXPECT_EQ(no_gaze.at<cv::Vec3b>(10, 30), kBlue);
  // The gaze on object 1 instead.
  seg.gaze_index = 1;
  const cv::Mat other = draw_cloud_overlay(cloud, seg, kSmall, 64, 48);
  EXPECT_EQ(other.at<cv::Vec3b>(10, 20), kBlue);
  EXPECT_EQ(other.at<cv::Vec3b>(10, 30), kRed);
  EXPECT_EQ(other.at<cv::Vec3b>(10, 40), kRed);
}

TEST(CloudOverlay, TheNearestPointWinsAPixelWhateverTheOrder) {
  ColorCloud cloud;
  cloud.push_back(seen_at(5, 5, 2.0));                 // 0: object, far
  cloud.push_back(seen_at(5, 5, 1.0, 120, 120, 120));  // 1: background, near: wins
  cloud.push_back(seen_at(15, 5, 1.0, 120, 120, 120));  // 2: background, near: wins
  cloud.push_back(seen_at(15, 5, 2.0));                 // 3: object, far
  cloud.push_back(seen_at(25, 5, 1.0));                 // 4: object, near: wins
  cloud.push_back(seen_at(25, 5, 3.0, 120, 120, 120));  // 5: background, far
  CloudSegmentation seg;
  seg.objects = {make_object(0, {0, 3, 4})};
  const cv::Mat img = draw_cloud_overlay(cloud, seg, kSmall, 64, 48);
  EXPECT_EQ(img.at<cv::Vec3b>(5, 5), cv::Vec3b(100, 100, 100));  // 360 / 6 + 40
  EXPECT_EQ(img.at<cv::Vec3b>(5, 15), cv::Vec3b(100, 100, 100));
  EXPECT_EQ(img.at<cv::Vec3b>(5, 25), kBlue);
  EXPECT_EQ(pixels_unlike(img, kBackground), 3);
}

TEST(CloudOverlay, PointsBehindOutsideOrNotFiniteAreSkipped) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  ColorCloud cloud;
  cloud.push_back(pcl::PointXYZRGB(0.0f, 0.0f, -1.0f, 0, 0, 0));   // behind the camera
  cloud.push_back(pcl::PointXYZRGB(0.0f, 0.0f, 0.0f, 0, 0, 0));    // at the optical centre
  cloud.push_back(pcl::PointXYZRGB(nan, 0.0f, 1.0f, 0, 0, 0));     // not finite
  cloud.push_back(pcl::PointXYZRGB(0.0f, 0.0f, nan, 0, 0, 0));
  cloud.push_back(pcl::PointXYZRGB(0.0f, std::numeric_limits<float>::infinity(), 1.0f, 0, 0, 0));
  cloud.push_back(pcl::PointXYZRGB(1e30f, 0.0f, 1.0f, 0, 0, 0));   // projects far outside
  cloud.push_back(seen_at(-5, 10, 1.0));                            // left of the image
  cloud.push_back(seen_at(70, 10, 1.0));                            // right of it
  cloud.push_back(seen_at(10, 100, 1.0));                           // below it
  cloud.push_back(seen_at(10, -3, 1.0));                            // above it
  cloud.push_back(seen_at(63.6, 30, 1.0));                          // rounds to column 64: outside
  const std::size_t skipped = cloud.size();
  cloud.push_back(seen_at(-0.4, 30, 1.0));  // rounds to column 0: inside
  cloud.push_back(seen_at(63.4, 40, 1.0));  // rounds to column 63: inside
  CloudSegmentation seg;
  pcl::Indices all;
  for (std::size_t i = 0; i < cloud.size(); ++i) all.push_back(static_cast<pcl::index_t>(i));
  seg.objects = {make_object(0, all), make_object(1, {-1, 1000})};  // indices outside the cloud are ignored
  const cv::Mat img = draw_cloud_overlay(cloud, seg, kSmall, 64, 48);
  EXPECT_EQ(img.at<cv::Vec3b>(30, 0), kBlue);
  EXPECT_EQ(img.at<cv::Vec3b>(40, 63), kBlue);
  EXPECT_EQ(pixels_unlike(img, kBackground), 2) << "the " << skipped << " other points are not drawn";

  // A cloud with nothing in view gives the background alone.
  cloud.resize(skipped);
  EXPECT_EQ(pixels_unlike(draw_cloud_overlay(cloud, seg, kSmall, 64, 48), kBackground), 0);
  EXPECT_EQ(pixels_unlike(draw_cloud_overlay(ColorCloud(), CloudSegmentation(), kSmall, 64, 48), kBackground), 0);
}

TEST(CloudOverlay, EachObjectIsLabelledNearItsCentroidAndTheGazeLabelIsLonger) {
  // 320 × 120 with the principal point at the centre; the centroid (0, 0, 1) projects onto it.
  const PinholeIntrinsics k{100.0, 100.0, 159.5, 59.5};
  CloudSegmentation seg;
  seg.objects = {make_object(0, {}, Eigen::Vector3d(0.0, 0.0, 1.0))};
  // The bounding box of the label's (bright, white) pixels; -1 when there are none.
  struct Box {
    int left = -1, right = -1, top = -1, bottom = -1;
  };
  const auto label_box = [](const cv::Mat& img) {
    Box b;
    for (int v = 0; v < img.rows; ++v)
      for (int u = 0; u < img.cols; ++u) {
        if (!bright(img.at<cv::Vec3b>(v, u))) continue;
        if (b.left < 0 || u < b.left) b.left = u;
        if (u > b.right) b.right = u;
        if (b.top < 0 || v < b.top) b.top = v;
        if (v > b.bottom) b.bottom = v;
      }
    return b;
  };
  const Box plain = label_box(draw_cloud_overlay(ColorCloud(), seg, k, 320, 120));
  ASSERT_GE(plain.left, 0) << "the object is labelled";
  // The label starts a little left of and ends just above the centroid's pixel (159, 59).
  EXPECT_GE(plain.left, 159 - 35);
  EXPECT_LT(plain.left, 159);
  EXPECT_GE(plain.top, 59 - 35);
  EXPECT_LE(plain.bottom, 59 + 2);
  seg.objects[0].at_gaze = true;
  seg.gaze_index = 0;
  const Box gaze = label_box(draw_cloud_overlay(ColorCloud(), seg, k, 320, 120));
  ASSERT_GE(gaze.left, 0);
  EXPECT_EQ(gaze.left, plain.left) << "the same label start";
  EXPECT_GT(gaze.right, plain.right + 20) << "the gaze object's label says so";

  // Another depth changes the text.
  seg.objects[0].at_gaze = false;
  CloudSegmentation nearer = seg, farther = seg;
  nearer.objects[0].centroid = Eigen::Vector3d(0.0, 0.0, 1.0);
  farther.objects[0].centroid = Eigen::Vector3d(0.0, 0.0, 2.5);
  EXPECT_GT(cv::norm(draw_cloud_overlay(ColorCloud(), nearer, k, 320, 120),
                     draw_cloud_overlay(ColorCloud(), farther, k, 320, 120), cv::NORM_L1),
            0.0);

  // A centroid behind the camera, or projecting absurdly far, gets no label.
  for (const Eigen::Vector3d& c : {Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(0.0, 0.0, -1.0),
                                   Eigen::Vector3d(1e9, 0.0, 1.0)}) {
    seg.objects[0].centroid = c;
    EXPECT_EQ(pixels_unlike(draw_cloud_overlay(ColorCloud(), seg, k, 320, 120), kBackground), 0) << c.transpose();
  }
}

TEST(CloudOverlay, BadSizesAndIntrinsicsAreNamed) {
  const ColorCloud cloud;
  const CloudSegmentation seg;
  RIS_EXPECT_THROW_MSG(draw_cloud_overlay(cloud, seg, kSmall, 0, 48), InputError, "0x48", "must be positive");
  RIS_EXPECT_THROW_MSG(draw_cloud_overlay(cloud, seg, kSmall, 64, -3), InputError, "64x-3", "must be positive");
  PinholeIntrinsics bad = kSmall;
  bad.fx = 0.0;
  RIS_EXPECT_THROW_MSG(draw_cloud_overlay(cloud, seg, bad, 64, 48), InputError, "fx = 0");
  bad = kSmall;
  bad.cy = std::numeric_limits<double>::quiet_NaN();
  RIS_EXPECT_THROW_MSG(draw_cloud_overlay(cloud, seg, bad, 64, 48), InputError, "cy = nan");
}

// The segmentation of a synthetic Kinect frame drawn through its own camera: every pixel shows its own point
// (the gaze object red, the other objects blue, the table grey, no reading dark), except where a label is.
TEST(CloudOverlay, ASegmentedTabletopIsDrawnPixelForPixel) {
  const SyntheticTabletop& s = scene(1);
  const CloudSegmentation seg = CloudSegmenter().segment(s.cloud, s.intrinsics);
  ASSERT_EQ(seg.objects.size(), 3u);
  ASSERT_TRUE(seg.gaze_index.has_value());
  const int w = static_cast<int>(s.cloud.width), h = static_cast<int>(s.cloud.height);
  const cv::Mat img = draw_cloud_overlay(s.cloud, seg, s.intrinsics, w, h);
  ASSERT_EQ(img.cols, w);
  ASSERT_EQ(img.rows, h);

  std::vector<int> owner(s.cloud.size(), -1);
  for (const CloudObject& o : seg.objects)
    for (const pcl::index_t i : o.indices) owner[static_cast<std::size_t>(i)] = static_cast<int>(o.index);
  // Around each label: from 35 px left of the centroid's pixel to 200 px right of it, from 35 px above it to 2 px
  // below it.
  std::vector<cv::Rect> label_zones;
  for (const CloudObject& o : seg.objects) {
    const Eigen::Vector2d c = s.intrinsics.project(o.centroid);
    label_zones.emplace_back(static_cast<int>(c.x()) - 35, static_cast<int>(c.y()) - 35, 235, 37);
    int text = 0;
    for (int v = std::max(0, label_zones.back().y); v < std::min(h, label_zones.back().br().y); ++v)
      for (int u = std::max(0, label_zones.back().x); u < std::min(w, label_zones.back().br().x); ++u)
        text += bright(img.at<cv::Vec3b>(v, u));
    EXPECT_GT(text, 10) << "object " << o.index << " has a label by its centroid";
  }

  int checked = 0, wrong = 0, red = 0, blue = 0, grey = 0, dark = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      bool in_label = false;
      for (const cv::Rect& z : label_zones) in_label = in_label || z.contains(cv::Point(u, v));
      if (in_label) continue;
      const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(w) + static_cast<std::size_t>(u);
      const pcl::PointXYZRGB& p = s.cloud[i];
      cv::Vec3b expected;
      if (!std::isfinite(p.z)) {
        expected = kBackground;
        ++dark;
      } else if (owner[i] < 0) {
        expected = grey_of(p);
        ++grey;
      } else if (static_cast<std::size_t>(owner[i]) == *seg.gaze_index) {
        expected = kRed;
        ++red;
      } else {
        expected = kBlue;
        ++blue;
      }
      ++checked;
      const cv::Vec3b got = img.at<cv::Vec3b>(v, u);
      if (got != expected && wrong++ < 5) {
        ADD_FAILURE() << "pixel (" << u << ", " << v << "): got " << got << ", expected " << expected;
      }
    }
  EXPECT_EQ(wrong, 0) << "of " << checked << " pixels";
  // Each kind is well represented: the sphere at the gaze, two other objects, the table, the void above it.
  // The gaze object sits at the image centre, inside its own label's zone: count its colour over the whole image.
  cv::Mat gaze_pixels;
  cv::inRange(img, cv::Scalar(kRed[0], kRed[1], kRed[2]), cv::Scalar(kRed[0], kRed[1], kRed[2]), gaze_pixels);
  EXPECT_GT(cv::countNonZero(gaze_pixels), 500) << red << " of them outside the label zones";
  EXPECT_GT(blue, 1000);
  EXPECT_GT(grey, 100000);
  EXPECT_GT(dark, 20000);
}

}  // namespace
}  // namespace ris::cloud
