// ris see: the Computer Vision component on images, folders, videos, cameras and (see --cloud) point clouds.
#include <fmt/format.h>
#include <iostream>
#include <nlohmann/json.hpp>

#include "common.h"
#include "ris/core/error.h"
#include "ris/vision/frame_source.h"
#include "ris/vision/image_features.h"
#include "ris/vision/overlay.h"
#include "vision_options.h"

namespace ris::app {

namespace {

struct SeeCmd {
  std::vector<std::string> sources;
  VisionArgs vision;
  std::string overlay;
  bool json = false;
  std::size_t max_frames = 0;
};

// out.png for one frame; out_0003.png for frame 3 of several.
std::string overlay_path(const std::string& pattern, std::size_t index, bool several) {
  if (!several) return pattern;
  const std::filesystem::path p(pattern);
  return (p.parent_path() / fmt::format("{}_{:04d}{}", p.stem().string(), index, p.extension().string())).string();
}

void print_frame(const vision::Frame& frame, const vision::ImageSegmentation& seg) {
  std::cout << fmt::format("{} [{}x{}]: {} object(s)\n", frame.source, seg.width, seg.height, seg.objects.size());
  if (seg.objects.empty()) return;
  std::cout << fmt::format("  {:>3} {:>8} {:>8} {:>8} {:>6} {:>7} {:>7} {:>6} {:>6} {:>6} {:>6}  {}\n", "#", "x", "y",
                           "area", "rot", "max", "min", "rect", "solid", "hue", "sat", "notes");
  for (std::size_t k = 0; k < seg.objects.size(); ++k) {
    const auto& o = seg.objects[k];
    const auto& f = o.features;
    std::string notes;
    if (seg.gaze && *seg.gaze == k) notes += "gaze ";
    if (o.touches_border) notes += "border ";
    if (o.robot) notes += fmt::format("robot ({:.3f}, {:.3f}, {:.3f}) m", o.robot->x(), o.robot->y(), o.robot->z());
    else if (o.camera) notes += fmt::format("camera ({:.3f}, {:.3f}, {:.3f}) m", o.camera->x(), o.camera->y(), o.camera->z());
    std::cout << fmt::format("  {:>3} {:>8.1f} {:>8.1f} {:>8.0f} {:>6.1f} {:>7.1f} {:>7.1f} {:>6.3f} {:>6.3f} {:>6.1f} {:>6.1f}  {}\n",
                             k, f[vision::kCentroidX], f[vision::kCentroidY], f[vision::kArea], f[vision::kRotation],
                             f[vision::kMaxAxis], f[vision::kMinAxis], f[vision::kRectangularity],
                             f[vision::kSolidity], f[vision::kHMean], f[vision::kSMean], notes);
  }
}

}  // namespace

void register_vision_commands(CLI::App& app) {
  auto sa = std::make_shared<SeeCmd>();
  CLI::App* see = app.add_subcommand("see", "Segment objects and measure their features in images, folders, videos or a camera");
  see->add_option("sources", sa->sources, "Image files, folders of images, video files, or camera:N / /dev/videoN");
  add_vision_options(*see, sa->vision);
  see->add_option("--overlay", sa->overlay, "Write an overlay PNG (Figure 4.2 style); out_NNNN.png per frame for several");
  see->add_flag("--json", sa->json, "Print one JSON line per frame");
  see->add_option("--max-frames", sa->max_frames, "Stop after this many frames (0: all; a camera needs a limit)");
  see->callback([sa] {
    if (sa->sources.empty()) throw InputError("ris see: no image given (an image, a folder, a video, camera:N, or --cloud FILE.pcd)");
    vision::ImageSegmenter segmenter(segmentation_params(sa->vision));
    auto source = vision::open_sources(sa->sources);
    const bool camera = source->describe().rfind("camera", 0) == 0;
    const std::size_t limit = sa->max_frames > 0 ? sa->max_frames : (camera ? 1 : 0);
    const bool several = sa->sources.size() > 1 || source->describe().find("image files") != std::string::npos ||
                         source->describe().rfind("video", 0) == 0 || limit > 1;
    vision::Frame frame;
    vision::ImageSegmentation seg;
    std::size_t n = 0;
    while ((limit == 0 || n < limit) && source->next(frame)) {
      attach_geometry(sa->vision, frame);
      segmenter.segment(frame, seg);
      if (sa->json) {
        nlohmann::json j = vision::to_json(seg);
        j["frame"] = n;
        j["source"] = frame.source;
        j["source_index"] = frame.index;
        std::cout << j.dump() << "\n";
      } else {
        print_frame(frame, seg);
      }
      if (!sa->overlay.empty()) {
        const std::string path = overlay_path(sa->overlay, n, several);
        vision::write_image(path, vision::draw_overlay(frame.bgr, seg));
        if (!sa->json) std::cout << "  overlay: " << path << "\n";
      }
      ++n;
    }
    if (n == 0) throw InputError("ris see: the source delivered no frame: " + source->describe());
  });
}

}  // namespace ris::app
