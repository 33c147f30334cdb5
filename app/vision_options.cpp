#include "vision_options.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common.h"
#include "ris/core/config.h"
#include "ris/core/error.h"
#include "ris/vision/image_features.h"

namespace ris::app {

void add_vision_options(CLI::App& cmd, VisionArgs& a) {
  const std::string g = "Segmentation";
  cmd.add_option("--method", a.method,
                 "rgb (layer subtraction), hsv (hue band), canny (edges) or depth (what stands on the support plane "
                 "of --depth); default rgb")
      ->check(CLI::IsMember({"rgb", "hsv", "canny", "depth"}))
      ->group(g);
  cmd.add_option("--seg-config", a.config_file, "JSON segmentation parameters (see README)")->group(g);
  cmd.add_option("--channels", a.channels, "rgb: layers to subtract, e.g. B-G (find blue), R-G (find red)")->group(g);
  cmd.add_option("--band", a.band, "rgb: band of the difference, lo,hi in [0,255]")->delimiter(',')->expected(2)->group(g);
  cmd.add_option("--hue", a.hue, "hsv: hue band lo,hi in degrees (lo > hi wraps through red)")
      ->delimiter(',')
      ->expected(2)
      ->group(g);
  cmd.add_flag("--reject", a.reject, "rgb/hsv: band reject (the background's colour is known) instead of band pass")
      ->group(g);
  cmd.add_option("--min-saturation", a.min_saturation, "hsv: ignore pixels less saturated than this [0,255]")->group(g);
  cmd.add_option("--min-value", a.min_value, "hsv: ignore pixels darker than this [0,255]")->group(g);
  cmd.add_option("--canny", a.canny, "canny: hysteresis thresholds low,high")->delimiter(',')->expected(2)->group(g);
  cmd.add_option("--min-height", a.min_height, "depth: objects stand at least this far above the plane [m] (default 0.002)")
      ->check(CLI::PositiveNumber)
      ->group(g);
  cmd.add_option("--kernel", a.kernel_percent, "morphology element, percent of the image size (default 1; 0: none)")
      ->check(CLI::NonNegativeNumber)
      ->group(g);
  cmd.add_option("--morphology", a.morphology, "closing (default), opening or none")
      ->check(CLI::IsMember({"closing", "opening", "none"}))
      ->group(g);
  cmd.add_option("--min-area", a.min_area, "drop objects smaller than this many pixels (default 50)")
      ->check(CLI::NonNegativeNumber)
      ->group(g);
  cmd.add_option("--max-objects", a.max_objects, "keep at most this many objects, largest first (0: all)")
      ->check(CLI::NonNegativeNumber)
      ->group(g);
  const std::string p = "Positions";
  cmd.add_option("--depth", a.depth, "depth image registered to the colour image (16-bit PNG in mm)")->group(p);
  cmd.add_option("--intrinsics", a.intrinsics, "camera intrinsics fx,fy,cx,cy [px]")->delimiter(',')->expected(4)->group(p);
  cmd.add_option("--transform", a.transform_file, "JSON 4x4 robot-from-camera transform O_H_CCD")->group(p);
}

namespace {
vision::Channel parse_channel(char c, const std::string& spec) {
  switch (c) {
    case 'R': case 'r': return vision::Channel::red;
    case 'G': case 'g': return vision::Channel::green;
    case 'B': case 'b': return vision::Channel::blue;
    default: throw InputError(fmt::format("--channels '{}': layers are R, G or B, e.g. B-G", spec));
  }
}
}  // namespace

vision::SegmentationParams segmentation_params(const VisionArgs& a) {
  vision::SegmentationParams p =
      a.config_file.empty() ? vision::SegmentationParams{} : vision::SegmentationParams::from_json(config::read_json_file(a.config_file));
  if (!a.method.empty()) p.method = vision::parse_segmentation_method(a.method);
  if (!a.channels.empty()) {
    if (a.channels.size() != 3 || a.channels[1] != '-')
      throw InputError(fmt::format("--channels '{}': expected two layers joined by '-', e.g. B-G", a.channels));
    p.rgb.plus = parse_channel(a.channels[0], a.channels);
    p.rgb.minus = parse_channel(a.channels[2], a.channels);
  }
  if (!a.band.empty()) {
    p.rgb.lo = a.band[0];
    p.rgb.hi = a.band[1];
  }
  if (!a.hue.empty()) {
    p.hsv.lo_deg = a.hue[0];
    p.hsv.hi_deg = a.hue[1];
  }
  if (a.reject) p.rgb.band = p.hsv.band = vision::Band::reject;
  if (a.min_saturation) p.hsv.min_saturation = *a.min_saturation;
  if (a.min_value) p.hsv.min_value = *a.min_value;
  if (!a.canny.empty()) {
    p.canny.low_threshold = a.canny[0];
    p.canny.high_threshold = a.canny[1];
  }
  if (a.min_height) p.depth.min_height_m = *a.min_height;
  if (a.kernel_percent) p.kernel_percent = *a.kernel_percent;
  if (!a.morphology.empty())
    p.morphology = a.morphology == "closing" ? vision::Morphology::closing
                   : a.morphology == "opening" ? vision::Morphology::opening
                                               : vision::Morphology::none;
  if (a.min_area) p.min_area_px = *a.min_area;
  if (a.max_objects) p.max_objects = *a.max_objects;
  // A flag of another method would be silently ignored: say so instead.
  const std::string m = vision::to_string(p.method);
  auto only_for = [&](bool given, const char* flag, vision::SegmentationMethod method) {
    if (given && p.method != method)
      throw InputError(fmt::format("{} applies to --method {}, but the method is {}", flag, vision::to_string(method), m));
  };
  only_for(!a.channels.empty(), "--channels", vision::SegmentationMethod::rgb_subtraction);
  only_for(!a.band.empty(), "--band", vision::SegmentationMethod::rgb_subtraction);
  only_for(!a.hue.empty(), "--hue", vision::SegmentationMethod::hsv_hue);
  only_for(a.min_saturation.has_value(), "--min-saturation", vision::SegmentationMethod::hsv_hue);
  only_for(a.min_value.has_value(), "--min-value", vision::SegmentationMethod::hsv_hue);
  only_for(!a.canny.empty(), "--canny", vision::SegmentationMethod::canny);
  only_for(a.min_height.has_value(), "--min-height", vision::SegmentationMethod::depth);
  if (p.method == vision::SegmentationMethod::depth && (a.depth.empty() || a.intrinsics.empty()))
    throw InputError("--method depth needs --depth and --intrinsics");
  if (a.reject && (p.method == vision::SegmentationMethod::canny || p.method == vision::SegmentationMethod::depth))
    throw InputError("--reject applies to --method rgb or hsv, but the method is " + m);
  p.validate();
  return p;
}

std::string first_image_option(const VisionArgs& a) {
  const std::pair<bool, const char*> given[] = {
      {!a.method.empty(), "--method"},   {!a.config_file.empty(), "--seg-config"}, {!a.channels.empty(), "--channels"},
      {!a.band.empty(), "--band"},       {!a.hue.empty(), "--hue"},                {a.reject, "--reject"},
      {a.min_saturation.has_value(), "--min-saturation"}, {a.min_value.has_value(), "--min-value"},
      {!a.canny.empty(), "--canny"},     {a.min_height.has_value(), "--min-height"},     {a.kernel_percent.has_value(), "--kernel"}, {!a.morphology.empty(), "--morphology"},
      {a.min_area.has_value(), "--min-area"}, {a.max_objects.has_value(), "--max-objects"},
      {!a.depth.empty(), "--depth"},     {!a.transform_file.empty(), "--transform"}};
  for (const auto& [set, name] : given)
    if (set) return name;
  return "";
}

void FrameGeometry::apply(vision::Frame& frame) const {
  if (!depth.empty() && depth.size() != frame.bgr.size())
    throw InputError(fmt::format("--depth is {}x{} but the frame from '{}' is {}x{}", depth.cols, depth.rows,
                                 frame.source, frame.bgr.cols, frame.bgr.rows));
  frame.depth = depth;
  frame.intrinsics = intrinsics;
  frame.robot_from_camera = robot_from_camera;
}

FrameGeometry load_geometry(const VisionArgs& a) {
  FrameGeometry g;
  if (!a.depth.empty()) {
    g.depth = cv::imread(a.depth, cv::IMREAD_ANYDEPTH);
    if (g.depth.empty()) throw InputError(fmt::format("depth image '{}' is missing or unreadable", a.depth));
    if (g.depth.type() != CV_16UC1 && g.depth.type() != CV_32FC1)
      throw InputError(fmt::format("depth image '{}' has type {}; it must be 16-bit (mm) or 32-bit float (m), one channel",
                                   a.depth, cv::typeToString(g.depth.type())));
  }
  if (!a.intrinsics.empty()) {
    g.intrinsics = vision::PinholeIntrinsics{a.intrinsics[0], a.intrinsics[1], a.intrinsics[2], a.intrinsics[3]};
    g.intrinsics->validate();
  }
  if (!a.transform_file.empty()) {
    if (a.depth.empty() || !g.intrinsics)
      throw InputError("--transform needs --depth and --intrinsics: a robot-frame position needs a camera-frame one");
    try {
      g.robot_from_camera = vision::transform_from_json(config::read_json_file(a.transform_file));
    } catch (const InputError& e) {
      throw InputError(fmt::format("--transform '{}': {}", a.transform_file, e.what()));
    }
  }
  return g;
}


}  // namespace ris::app
