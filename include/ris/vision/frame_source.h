// Where frames come from: image files, a folder of images, a video file, a V4L2 camera, or memory (the
// simulated camera, or any caller that already holds images).
#pragma once

#include <deque>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <condition_variable>
#include <string>
#include <vector>

#include "ris/vision/frame.h"

namespace ris::vision {

/// A stream of frames. next() fills `out` and returns true, or returns false at the end of the stream (a
/// normal outcome); it throws InputError when a frame cannot be read (the message names the file or device).
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// The next frame into `out`; false at the end. An InputError for a frame that cannot be read (a corrupt
  /// file) leaves a source that is not live() at the frame after it.
  virtual bool next(Frame& out) = 0;
  /// What the source reads, e.g. "3 image files", "video clip.avi", "camera /dev/video0".
  virtual std::string describe() const = 0;
  /// How many frames the source holds, when known in advance (still images).
  virtual std::optional<std::size_t> frame_count() const { return std::nullopt; }
  /// True for a live source (a camera) whose stream never ends by itself.
  virtual bool live() const { return false; }
};

/// Still images, in the order given. A file that cannot be read is an InputError when its turn comes; the
/// source has then moved past it, so the caller may go on with the next.
class ImageFileSource : public FrameSource {
 public:
  explicit ImageFileSource(std::vector<std::filesystem::path> files);
  bool next(Frame& out) override;
  std::string describe() const override;
  std::optional<std::size_t> frame_count() const override { return files_.size(); }

 private:
  std::vector<std::filesystem::path> files_;
  std::size_t i_ = 0;
};

/// The image files of a folder (png, jpg, jpeg, bmp, tif, tiff, ppm, pgm, webp; not recursive), in name order.
/// Throws InputError when the folder does not exist or holds no image file.
std::unique_ptr<FrameSource> open_image_folder(const std::filesystem::path& folder);

/// A video file read with OpenCV's videoio (FFmpeg). Throws InputError naming the file when it cannot be opened.
class VideoFileSource : public FrameSource {
 public:
  explicit VideoFileSource(const std::filesystem::path& file);
  ~VideoFileSource() override;
  bool next(Frame& out) override;
  std::string describe() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A V4L2 camera (/dev/videoN). Throws InputError when no such camera is present or it cannot be opened.
class CameraSource : public FrameSource {
 public:
  /// `device` is an index (0 for /dev/video0) or a path such as "/dev/video2". `max_frames` > 0 ends the stream
  /// after that many frames; 0 streams until the caller stops.
  explicit CameraSource(const std::string& device, int width = 640, int height = 480, std::size_t max_frames = 0);
  ~CameraSource() override;
  bool next(Frame& out) override;
  std::string describe() const override;
  bool live() const override { return true; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Frames handed over in memory: a producer (e.g. the simulated camera) push()es them and close()s the stream
/// when done; a consumer calls next(), which waits for the next frame and returns false once the stream is closed
/// and drained. try_next() does not wait. Thread-safe: producers and consumers may run on different threads.
class MemoryFrameSource : public FrameSource {
 public:
  explicit MemoryFrameSource(std::string name = "memory") : name_(std::move(name)) {}
  /// Queues a frame; it gets the next index and, when empty, this source's name as its `source`. Throws
  /// InputError after close().
  void push(Frame frame);
  /// Ends the stream: next() returns false once the queued frames are taken.
  void close();
  /// Waits for a frame (or the end of the stream).
  bool next(Frame& out) override;
  /// Takes a frame if one is queued; false otherwise, without waiting.
  bool try_next(Frame& out);
  std::size_t pending() const;
  std::string describe() const override { return name_; }

 private:
  std::string name_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Frame> queue_;
  std::size_t pushed_ = 0;
  bool closed_ = false;
};

/// Frames produced on demand by a function (e.g. "render the simulated camera now"), which returns false at
/// the end of its stream.
class CallbackFrameSource : public FrameSource {
 public:
  CallbackFrameSource(std::function<bool(Frame&)> produce, std::string name)
      : produce_(std::move(produce)), name_(std::move(name)) {}
  bool next(Frame& out) override { return produce_(out); }
  std::string describe() const override { return name_; }

 private:
  std::function<bool(Frame&)> produce_;
  std::string name_;
};

/// Opens a source by specification: "camera:N" or "/dev/videoN" → CameraSource (ending after
/// `camera_frames` frames, 0 = never); a folder → its images; a video extension (avi, mp4, mkv, mov, webm, mjpeg)
/// → VideoFileSource; anything else → one image file.
std::unique_ptr<FrameSource> open_source(const std::string& spec, std::size_t camera_frames = 0);
/// Several specifications, one after another.
std::unique_ptr<FrameSource> open_sources(const std::vector<std::string>& specs, std::size_t camera_frames = 0);

}  // namespace ris::vision
