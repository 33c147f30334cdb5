// Point clouds in and out of the 3D vision pipeline: PCD files, clouds from depth images, PLY meshes, and the
// JSON form of a segmentation result.
//
// Conventions: clouds are in the camera optical frame of camera.h (x right, y down, z forward) in metres;
// colour images are OpenCV's 8-bit BGR.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>
#include <opencv2/core/mat.hpp>
#include <pcl/PolygonMesh.h>

#include "ris/vision/camera.h"
#include "ris/cloud/segmentation.h"

namespace ris::cloud {

/// Reads a PCD file (ASCII, binary or binary_compressed) with fields x, y, z and optionally rgb or rgba; a cloud
/// without colour gets R = G = B = 0. Organization (width × height) is kept.
/// Throws InputError naming the path when the file cannot be read, is not a PCD file, has no x/y/z fields or no
/// points.
ColorCloud load_pcd(const std::filesystem::path& path);

/// Writes `cloud` as a PCD file (binary, or ASCII when `binary` is false). Throws InputError naming the path when
/// the cloud has no points or the file cannot be written.
void save_pcd(const std::filesystem::path& path, const ColorCloud& cloud, bool binary = true);

/// Writes a triangle mesh as an ASCII PLY file. Throws InputError naming the path when the mesh has no vertices
/// or the file cannot be written.
void save_mesh_ply(const std::filesystem::path& path, const pcl::PolygonMesh& mesh);

/// The organized cloud (depth.cols × depth.rows) seen by a pinhole camera: pixel (u, v) of depth z becomes
/// intrinsics.deproject(u, v, z). `depth` is CV_16UC1 in millimetres (0 = no reading) or CV_32FC1 in metres
/// (0, negative, NaN or infinite = no reading); pixels without a reading become NaN points. `color`, when not
/// empty, is a CV_8UC3 BGR image of the same size registered to the depth image; otherwise R = G = B = 0.
/// Throws InputError naming the bad image type or size, an empty depth image, or bad intrinsics.
ColorCloud cloud_from_depth(const cv::Mat& depth, const vision::PinholeIntrinsics& intrinsics, const cv::Mat& color = cv::Mat());

/// The cloud a command names: "synthetic[:SEED]" (make_synthetic_tabletop with that seed; `intrinsics` becomes
/// its camera's), a .pcd file (load_pcd), or a depth image (vision::read_depth_image) back-projected with
/// `intrinsics`, which it then needs, and coloured by the BGR image at `color` when that is not empty. Throws
/// InputError naming the spec: a bad seed, a depth image without intrinsics, an unreadable file.
ColorCloud load_cloud(const std::string& spec, std::optional<vision::PinholeIntrinsics>& intrinsics,
                      const std::string& color = "");

/// The result as JSON: the stage counts ("input_points", "finite_points", "voxel_points", "planes" with their
/// "coefficients" [a, b, c, d] and "inliers", "remaining_points"), "resolution_m", "cluster_tolerance_m",
/// "gaze_index" (null without objects) and "objects", each with "index", "points", "voxels", "features" (an
/// object named by cloud_feature_schema()), "centroid" [x, y, z], "obb" {"centre", "rotation" (3 rows),
/// "extents"}, "at_gaze", "gaze_angle_rad" and "mesh_triangles" (null without a mesh). Point indices are left
/// out.
nlohmann::json to_json(const CloudSegmentation& segmentation);

}  // namespace ris::cloud
