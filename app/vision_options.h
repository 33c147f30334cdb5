// Command-line options shared by the subcommands that look at images (see, teach --image, recognize --image).
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ris/features/feature_schema.h"
#include "ris/inference/recognition.h"
#include "ris/vision/frame.h"
#include "ris/vision/image_segmentation.h"

namespace ris::app {

struct VisionArgs {
  std::string config_file;              ///< JSON SegmentationParams; flags given override its fields.
  std::string method;                   ///< rgb | hsv | canny | depth
  std::string channels;                 ///< e.g. "B-G": plus and minus RGB layers
  std::vector<double> band;             ///< lo,hi of the RGB difference [0..255]
  std::vector<double> hue;              ///< lo,hi [deg]
  bool reject = false;                  ///< band reject instead of band pass (rgb and hsv)
  std::optional<double> min_saturation; ///< [0..255]
  std::optional<double> min_value;      ///< [0..255]
  std::vector<double> canny;            ///< low,high thresholds
  std::optional<double> min_height;     ///< depth: [m] above the support plane
  std::optional<double> kernel_percent;
  std::string morphology;               ///< closing | opening | none
  std::optional<double> min_area;
  std::optional<std::size_t> max_objects;
  std::string depth;                    ///< depth image (16-bit PNG in mm, or a 32-bit float EXR/TIFF in m)
  std::vector<double> intrinsics;       ///< fx,fy,cx,cy [px]
  std::string transform_file;           ///< JSON 4x4 O_H_CCD
};

void add_vision_options(CLI::App& cmd, VisionArgs& args);
/// The segmentation parameters: the config file's (or the defaults), then each flag given. Throws InputError
/// naming a flag that does not apply to the resulting method (e.g. --hue with --method canny).
vision::SegmentationParams segmentation_params(const VisionArgs& args);
/// The first segmentation or positions flag given other than --intrinsics, e.g. "--hue"; empty when none (for
/// commands where they do not apply).
std::string first_image_option(const VisionArgs& args);

/// Depth, intrinsics and transform from the options, read once.
struct FrameGeometry {
  cv::Mat depth;
  std::optional<vision::PinholeIntrinsics> intrinsics;
  std::optional<Eigen::Isometry3d> robot_from_camera;
  /// Attaches them to a frame; throws InputError when the depth image's size differs from the frame's.
  void apply(vision::Frame& frame) const;
};
/// Throws InputError naming the file on an unreadable depth image or transform, and when --transform comes
/// without --depth and --intrinsics (it could not be used).
FrameGeometry load_geometry(const VisionArgs& args);

}  // namespace ris::app
