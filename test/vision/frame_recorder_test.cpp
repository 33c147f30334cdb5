// Recording frames: numbered PNGs in a folder or a video file.
#include "ris/vision/frame_recorder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/core.hpp>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::vision {
namespace {

TEST(FrameRecorder, WritesNumberedFramesOrAVideo) {
  const test::TempDir dir;
  Frame f;
  f.bgr = cv::Mat(48, 64, CV_8UC3, cv::Scalar(10, 200, 30));
  {
    FrameRecorder folder(dir / "frames");
    for (int i = 0; i < 3; ++i) folder.write(f);
    EXPECT_EQ(folder.frames(), 3u);
    EXPECT_FALSE(folder.is_video());
  }
  EXPECT_TRUE(std::filesystem::exists(dir / "frames/frame_00002.png"));
  RIS_EXPECT_THROW_MSG(FrameRecorder(dir / "frames"), InputError, "already holds recorded frames");
  {
    FrameRecorder video(dir / "motion.avi", 10);
    for (int i = 0; i < 5; ++i) video.write(f);
    Frame other;
    other.bgr = cv::Mat(10, 10, CV_8UC3);
    RIS_EXPECT_THROW_MSG(video.write(other), InputError, "10x10", "64x48");
  }
  EXPECT_GT(std::filesystem::file_size(dir / "motion.avi"), 0u);
  RIS_EXPECT_THROW_MSG(FrameRecorder(dir / "x", 0.0), InputError, "fps = 0");
}

}  // namespace
}  // namespace ris::vision
