#include "ris/vision/frame_recorder.h"

#include <cctype>
#include <fmt/format.h>
#include <opencv2/videoio.hpp>

#include "ris/core/error.h"
#include "ris/vision/overlay.h"

namespace ris::vision {

struct FrameRecorder::Impl {
  std::filesystem::path path;
  double fps = 25.0;
  bool video = false;
  cv::VideoWriter writer;
  cv::Size size;
};

FrameRecorder::FrameRecorder(const std::filesystem::path& path, double fps) : impl_(std::make_unique<Impl>()) {
  if (!(fps > 0.0 && fps <= 1000.0)) throw InputError(fmt::format("recorder: fps = {} must be in (0, 1000]", fps));
  impl_->path = path;
  impl_->fps = fps;
  std::string ext = path.extension().string();
  for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  impl_->video = ext == ".mp4" || ext == ".avi" || ext == ".mkv";
  std::error_code ec;
  const std::filesystem::path folder = impl_->video ? path.parent_path() : path;
  if (!folder.empty()) std::filesystem::create_directories(folder, ec);
  if (ec) throw InputError(fmt::format("recorder: cannot create '{}': {}", folder.string(), ec.message()));
  if (!impl_->video && std::filesystem::exists(path / "frame_00000.png"))
    throw InputError(fmt::format("recorder: '{}' already holds recorded frames; choose an empty folder", path.string()));
}

FrameRecorder::~FrameRecorder() = default;

bool FrameRecorder::is_video() const { return impl_->video; }

void FrameRecorder::write(const Frame& frame) {
  if (frame.bgr.empty()) throw InputError("recorder: the frame is empty");
  if (!impl_->video) {
    write_image((impl_->path / fmt::format("frame_{:05d}.png", count_)).string(), frame.bgr);
    ++count_;
    return;
  }
  if (!impl_->writer.isOpened()) {
    std::string ext = impl_->path.extension().string();
    for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    const int fourcc = ext == ".avi" ? cv::VideoWriter::fourcc('M', 'J', 'P', 'G') : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
    impl_->size = frame.bgr.size();
    if (!impl_->writer.open(impl_->path.string(), cv::CAP_FFMPEG, fourcc, impl_->fps, impl_->size))
      throw InputError(fmt::format("recorder: cannot open the video '{}' for writing", impl_->path.string()));
  }
  if (frame.bgr.size() != impl_->size)
    throw InputError(fmt::format("recorder: frame {}x{} differs from the video's {}x{}", frame.bgr.cols, frame.bgr.rows,
                                 impl_->size.width, impl_->size.height));
  impl_->writer.write(frame.bgr);
  ++count_;
}

}  // namespace ris::vision
