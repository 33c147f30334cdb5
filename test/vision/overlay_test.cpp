// Drawing what was perceived over the image, and writing colour and depth images.
#include "ris/vision/overlay.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ris/core/error.h"
#include "ris/vision/image_segmentation.h"
#include "support/test_util.h"

namespace ris::vision {
namespace {

TEST(VisionOverlay, DrawsTheObjectsOnACopyAndChecksTheImageSize) {
  // A blue square on a light table, which the default segmentation (B - G) finds.
  cv::Mat bgr(120, 160, CV_8UC3, cv::Scalar(200, 205, 210));
  cv::rectangle(bgr, cv::Rect(60, 40, 40, 40), cv::Scalar(210, 90, 40), cv::FILLED);
  Frame frame;
  frame.bgr = bgr;
  const ImageSegmentation seg = ImageSegmenter(SegmentationParams{}).segment(frame);
  ASSERT_EQ(seg.objects.size(), 1u);
  const cv::Mat before = bgr.clone();
  const cv::Mat drawn = draw_overlay(bgr, seg, {"square"}, 0);
  EXPECT_EQ(cv::norm(bgr, before, cv::NORM_INF), 0.0) << "the input is not drawn on";
  ASSERT_EQ(drawn.size(), bgr.size());
  EXPECT_GT(cv::norm(drawn, bgr, cv::NORM_L1), 0.0);
  // The highlight colour (green) draws at least the box around the 40 px square.
  const cv::Scalar green = OverlayStyle{}.highlight;
  cv::Mat highlighted;
  cv::inRange(drawn, green, green, highlighted);
  EXPECT_GT(cv::countNonZero(highlighted), 4 * 40);
  const cv::Mat plain = draw_overlay(bgr, seg, {"square"});
  cv::inRange(plain, green, green, highlighted);
  EXPECT_EQ(cv::countNonZero(highlighted), 0) << "no highlight asked for";
  RIS_EXPECT_THROW_MSG(draw_overlay(cv::Mat(), seg), InputError, "empty");
  RIS_EXPECT_THROW_MSG(draw_overlay(cv::Mat(60, 80, CV_8UC3), seg), InputError, "80x60");
}

TEST(VisionOverlay, DepthGoesToSixteenBitMillimetresAndBack) {
  const test::TempDir dir;
  cv::Mat depth(4, 5, CV_32FC1, cv::Scalar(0.9));
  depth.at<float>(0, 0) = 0.0f;                                       // no reading
  depth.at<float>(0, 1) = std::numeric_limits<float>::quiet_NaN();    // no reading
  depth.at<float>(0, 2) = 70.0f;                                      // beyond 65.535 m: saturates
  depth.at<float>(0, 3) = 1.2346f;                                    // rounds to the millimetre
  const std::string png = (dir / "d.png").string();
  write_depth_png(png, depth);
  const cv::Mat mm = read_depth_image(png);
  ASSERT_EQ(mm.type(), CV_16UC1);
  ASSERT_EQ(mm.size(), depth.size());
  EXPECT_EQ(mm.at<std::uint16_t>(0, 0), 0);
  EXPECT_EQ(mm.at<std::uint16_t>(0, 1), 0);
  EXPECT_EQ(mm.at<std::uint16_t>(0, 2), 65535);
  EXPECT_EQ(mm.at<std::uint16_t>(0, 3), 1235);
  EXPECT_EQ(mm.at<std::uint16_t>(3, 4), 900);
  RIS_EXPECT_THROW_MSG(write_depth_png((dir / "d.jpg").string(), depth), InputError, "d.jpg", ".png");
  RIS_EXPECT_THROW_MSG(write_depth_png(png, mm), InputError, "CV_32FC1");
  // A colour image is not a depth image; a missing one is named.
  const std::string colour = (dir / "c.png").string();
  write_image(colour, cv::Mat(4, 5, CV_8UC3, cv::Scalar(1, 2, 3)));
  RIS_EXPECT_THROW_MSG(read_depth_image(colour), InputError, "c.png", "8 bits per sample");
  RIS_EXPECT_THROW_MSG(read_depth_image((dir / "none.png").string()), InputError, "depth image", "none.png", "does not exist");
  RIS_EXPECT_THROW_MSG(write_image((dir / "e.png").string(), cv::Mat()), InputError, "e.png", "empty");
}

}  // namespace
}  // namespace ris::vision
