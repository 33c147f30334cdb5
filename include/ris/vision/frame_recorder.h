// Recording frames: to a folder of numbered PNG files or to a video file (FFmpeg through OpenCV), chosen by the
// path: a name ending in .mp4, .avi or .mkv is a video, anything else a folder.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "ris/vision/frame.h"

namespace ris::vision {

class FrameRecorder {
 public:
  /// Creates the folder (it must not hold recorded frames already) or prepares the video (at `fps`; the file is
  /// opened by the first frame, which sets its size). Throws InputError naming the path when it cannot be
  /// created.
  explicit FrameRecorder(const std::filesystem::path& path, double fps = 25.0);
  ~FrameRecorder();
  FrameRecorder(const FrameRecorder&) = delete;
  FrameRecorder& operator=(const FrameRecorder&) = delete;
  /// Appends a frame's colour image. Throws InputError when it cannot be written (a video that cannot be opened
  /// fails here, at the first frame) or its size changes in a video.
  void write(const Frame& frame);
  std::size_t frames() const { return count_; }
  bool is_video() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t count_ = 0;
};

}  // namespace ris::vision
