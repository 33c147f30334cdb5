// A seeded synthetic Kinect-like frame: a camera looking down at a table with a box, a sphere and a cylinder on
// it, ray-cast per pixel, with depth noise and dropouts, and the ground truth to check a segmentation against.
//
// Frames (metres): the world frame has its origin on the table top below the camera, x right, y forward
// (horizontal, away from the camera), z up; the table top is z = 0. The camera sits at (0, 0, camera_height_m),
// pitched down by camera_pitch_deg about world x; its optical frame is that of camera.h (x right, y down,
// z forward). Every output point, centroid and plane is in the camera frame.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "ris/core/config.h"
#include "ris/vision/camera.h"

namespace ris::cloud {

/// Parameters of make_synthetic_tabletop(). The defaults see the table from 0.8 m (bottom rows) to 1.2 m (its far
/// edge, about 90 rows from the top; the rows above see nothing), with the objects about 1 m away.
struct SyntheticTabletopParams {
  int width = 640;               ///< Image width [px].
  int height = 480;              ///< Image height [px].
  vision::PinholeIntrinsics intrinsics;  ///< Camera intrinsics; defaults fx = fy = 525, cx = 319.5, cy = 239.5 [px].
  double camera_height_m = 0.866;  ///< Height of the optical centre above the table top [m].
  double camera_pitch_deg = 60.0;  ///< Angle of the optical axis below the horizontal [deg], in (0, 90].
  double table_width_m = 1.6;      ///< Table extent along world x, centred on the camera [m].
  double table_near_m = 0.05;      ///< Near edge of the table: world y [m].
  double table_far_m = 0.9;        ///< Far edge of the table: world y [m], > table_near_m.
  bool objects = true;             ///< Put the three objects on the table (false: a table-only frame).
  double object_jitter_m = 0.02;   ///< Each object's position is shifted uniformly in [-j, j] along x and y [m],
                                   ///< at most 0.04.
  double depth_noise = 1.5e-3;     ///< Depth noise: sigma = depth_noise · z² [1/m], along the pixel's ray.
  double dropout_fraction = 0.02;  ///< Fraction of the hit pixels randomly returned as NaN, in [0, 1).
  double min_range_m = 0.4;        ///< Hits nearer than this depth are NaN [m].
  double max_range_m = 4.0;        ///< Hits farther than this depth are NaN [m].
  double color_noise = 3.0;        ///< Colour noise: sigma per 8-bit channel [0, 255 scale].
  std::uint64_t seed = 1;          ///< Seeds object placement, box yaw, noise and dropouts (std::mt19937_64).

  /// Throws InputError naming the first field out of range and its value.
  void validate() const;
  template <class V>
  void fields(V& v) {
    v("width", width)("height", height)("intrinsics", intrinsics)("camera_height_m", camera_height_m)(
        "camera_pitch_deg", camera_pitch_deg)("table_width_m", table_width_m)("table_near_m", table_near_m)(
        "table_far_m", table_far_m)("objects", objects)("object_jitter_m", object_jitter_m)("depth_noise", depth_noise)(
        "dropout_fraction", dropout_fraction)("min_range_m", min_range_m)("max_range_m", max_range_m)(
        "color_noise", color_noise)("seed", seed);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static SyntheticTabletopParams from_json(const nlohmann::json& j, const std::string& path = "synthetic") {
    return config::from_json<SyntheticTabletopParams>(j, path);
  }
};

/// Ground truth of one object.
struct SyntheticObjectTruth {
  std::string name;   ///< "box", "sphere" or "cylinder".
  int label = 0;      ///< Its value in SyntheticTabletop::labels (1, 2, 3).
  Eigen::Vector3d shape_centre = Eigen::Vector3d::Zero();      ///< Centre of the solid [m], camera frame.
  Eigen::Vector3d visible_centroid = Eigen::Vector3d::Zero();  ///< Mean of the noise-free hit points of every
                                                               ///< pixel that sees it in range (dropouts
                                                               ///< included) [m], camera frame.
  std::size_t visible_pixels = 0;                              ///< Pixels that see it in range.
  std::array<std::uint8_t, 3> color{};                         ///< Its colour before noise (R, G, B).
};

/// A synthetic frame and its ground truth.
struct SyntheticTabletop {
  pcl::PointCloud<pcl::PointXYZRGB> cloud;  ///< Organized width × height, camera frame [m]; NaN where nothing is
                                            ///< hit in range or the pixel dropped out; is_dense = false.
  std::vector<int> labels;                  ///< Per pixel (v * width + u): what its ray hits in range, -1 nothing,
                                            ///< 0 table, else the object's label (dropped pixels keep theirs).
  std::vector<SyntheticObjectTruth> objects;  ///< Box, sphere, cylinder (empty when params.objects is false).
  Eigen::Vector4d table_plane = Eigen::Vector4d::Zero();  ///< Table top (a, b, c, d), unit normal towards the
                                                          ///< camera (d > 0), camera frame [-, m].
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();  ///< Camera pose in the world frame.
  vision::PinholeIntrinsics intrinsics;  ///< The intrinsics used.
};

/// Ray-casts one frame: per pixel the exact nearest intersection with the table rectangle, the box (yawed about
/// world z), the sphere and the upright cylinder (side and top cap). Same params (and seed) → identical frame.
/// Throws InputError when `params` does not validate.
SyntheticTabletop make_synthetic_tabletop(const SyntheticTabletopParams& params = {});

}  // namespace ris::cloud
