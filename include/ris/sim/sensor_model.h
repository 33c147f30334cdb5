// The simulated RGB-D sensor: an ideal rendering turned into the frame a real camera gives (imperfections.h).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "ris/sim/imperfections.h"
#include "ris/vision/frame.h"

namespace ris::sim {

/// The sensor: turns an ideal rendering into the frame an RGB-D camera would give. Holds its buffers and the
/// exposure's drift state, so one model serves one camera.
class SensorModel {
 public:
  SensorModel(DepthNoiseParams depth, ColorNoiseParams color, std::uint64_t seed);
  /// Restarts the frame sequence (the noise of frame k depends on the seed and k only).
  void restart() { frame_ = 0; }  // (the drift state restarts with frame 0)
  /// `ideal` was rendered with intrinsics `rendered`; `out` gets the image a camera with intrinsics `truth` sees,
  /// with the sensor's noise. Only `bgr` and `depth` of `out` are written. The depth of `ideal` is exact (CV_32FC1
  /// metres, 0 where nothing is seen). `shiny`: a shiny plane in the camera frame (n·p + d = 0, |n| = 1), e.g. the
  /// table top, whose mirror spot loses its readings (DepthNoiseParams::specular_cone_deg).
  void apply(const vision::Frame& ideal, const vision::PinholeIntrinsics& rendered,
             const vision::PinholeIntrinsics& truth, vision::Frame& out,
             const std::optional<Eigen::Vector4d>& shiny = std::nullopt);
  std::uint64_t frames() const { return frame_; }

 private:
  DepthNoiseParams depth_;
  ColorNoiseParams color_;
  std::uint64_t seed_;
  std::uint64_t frame_ = 0;
  // Buffers reused frame to frame.
  cv::Mat map_x_, map_y_, depth_x_, depth_y_, bgr_, z_, vignette_, noise_, uniform_, colour_noise_;
  std::array<double, 8> map_for_{};  ///< The intrinsics (true, then rendered) the maps and vignette were made for.
  std::vector<float> shadow_row_;
  double exposure_ = 0.0;            ///< Exposure drift: gain − 1.
  std::array<double, 3> white_balance_{};  ///< Per channel (B, G, R) drift of the gain.
};

}  // namespace ris::sim
