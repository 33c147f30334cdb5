#include "ris/cloud/io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <exception>
#include <fstream>
#include <limits>
#include <new>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/exceptions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include "ris/core/error.h"
#include "ris/core/text.h"
#include "ris/cloud/features.h"
#include "ris/cloud/synthetic_tabletop.h"
#include "ris/vision/image_segmentation.h"

namespace ris::cloud {

namespace {

const pcl::PCLPointField* find_field(const pcl::PCLPointCloud2& blob, const std::string& name) {
  for (const pcl::PCLPointField& f : blob.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

std::string quoted(const std::filesystem::path& path) { return "\"" + path.string() + "\""; }

// Checks the PCD header before pcl::PCDReader sees the file: PCL 1.13 crashes on some files that are not PCD
// (a header without FIELDS or POINTS), and allocates what POINTS declares before it reads a byte, so a header
// may not declare more points than the file can hold. Returns the declared number of points.
std::uint64_t check_pcd_header(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read point cloud " + quoted(path) + ": cannot open the file");
  const std::set<std::string> keys = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                      "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
  const auto bad = [&](const std::string& what) {
    return InputError("cannot read point cloud " + quoted(path) + ": " + what);
  };
  std::set<std::string> seen;
  std::uint64_t points = 0;
  std::vector<std::uint64_t> sizes, counts;
  std::size_t fields = 0;
  std::string data;
  std::string line;
  for (int n = 0; n < 64 && std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (keys.count(key) == 0) {
      throw bad("not a PCD file (unexpected header line \"" + printable(line, 40) + "\")");
    }
    seen.insert(key);
    if (key == "POINTS" && !(words >> points)) throw bad("bad POINTS line \"" + printable(line, 40) + "\"");
    if (key == "FIELDS") {
      // A name twice: PCL's compressed reader then copies from a field it never laid out (a null read).
      std::set<std::string> names;
      for (std::string field; words >> field; ++fields)
        if (!names.insert(field).second) throw bad("its header names the field '" + printable(field, 20) + "' twice");
    }
    // SIZE and COUNT: one positive whole number per field (PCL reads past a point for a field of COUNT 0).
    std::vector<std::uint64_t>* list = key == "SIZE" ? &sizes : key == "COUNT" ? &counts : nullptr;
    for (std::string word; list && words >> word;) {
      const std::optional<std::uint64_t> v = whole_number(word);
      if (!v || *v == 0 || *v > (1u << 20)) throw bad(key + " has '" + printable(word, 20) + "', expected a count of 1 or more");
      list->push_back(*v);
    }
    if (key == "DATA") {
      words >> data;
      // As PCL 1.13 reads it, by prefix: "binary_compressed?" is compressed data to PCL, so it is checked as such
      // (fuzz_pcd found a heap overflow in readBodyBinary behind "DATA binary_compressed?").
      data = data.starts_with("binary_compressed") ? "binary_compressed" : data.starts_with("binary") ? "binary" : "ascii";
      break;
    }
  }
  // PCL 1.13's header loop does not stop at DATA: it goes on reading lines, skipping empty ones and those that
  // start with '#', and takes any that starts with a header key (by prefix, after blanks) as a header line, even
  // inside binary data. Binary data that begins "FIELDS..." thus redefines the fields after the sizes were read,
  // and PCL then copies past its buffers (found by fuzz_pcd). Refuse data that PCL would read as header.
  if (seen.count("DATA") != 0) {
    const std::streampos data_at = in.tellg();
    const char* pcl_keys[] = {"VERSION", "FIELDS", "COLUMNS", "SIZE",   "TYPE", "COUNT",
                              "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      const std::size_t first = line.find_first_not_of(" \t\n\v\f\r");
      if (first == std::string::npos) break;
      const std::string_view rest = std::string_view(line).substr(first);
      if (rest[0] == '#') continue;
      for (const char* key : pcl_keys) {
        if (rest.substr(0, std::char_traits<char>::length(key)) == key) {
          throw bad("its data begins like a header line (\"" + printable(std::string(rest), 40) +
                    "\"), which PCL would read as one");
        }
      }
      break;
    }
    in.clear();
    in.seekg(data_at);
  }
  for (const char* required : {"FIELDS", "SIZE", "TYPE", "WIDTH", "POINTS", "DATA"}) {
    if (seen.count(required) == 0) throw bad(std::string("not a PCD file (no ") + required + " line in its header)");
  }
  if (fields == 0 || sizes.size() != fields || (!counts.empty() && counts.size() != fields)) {
    throw bad("its header names " + std::to_string(fields) + " fields with " + std::to_string(sizes.size()) +
              " sizes and " + std::to_string(counts.size()) + " counts");
  }
  // Bytes per point: the fields' sizes times their counts (1 where COUNT is missing).
  std::uint64_t point_bytes = 0;
  for (std::size_t i = 0; i < sizes.size(); ++i) point_bytes += sizes[i] * (i < counts.size() ? counts[i] : 1);
  std::error_code ec;
  const std::uint64_t file_bytes = std::filesystem::file_size(path, ec);
  if (ec) throw bad("cannot read its size: " + ec.message());
  // ASCII takes at least two bytes a value ("0 "), binary point_bytes a point; LZF expands at most about 100
  // times, and binary_compressed stores the uncompressed size, which PCL allocates.
  const double room = data == "ascii"    ? double(file_bytes) / 2.0
                      : data == "binary" ? double(file_bytes) / double(std::max<std::uint64_t>(point_bytes, 1))
                                         : 100.0 * double(file_bytes) / double(std::max<std::uint64_t>(point_bytes, 1));
  if (double(points) > room) {
    throw bad("its header declares " + std::to_string(points) + " points of " + std::to_string(point_bytes) +
              " bytes, more than the " + std::to_string(file_bytes) + "-byte file can hold (DATA " + printable(data, 20) +
              ")");
  }
  if (data == "binary_compressed") {
    // The data starts with the compressed and the uncompressed size (little-endian 32-bit): PCL allocates the
    // latter as given.
    unsigned char sizes_le[8] = {};
    if (!in.read(reinterpret_cast<char*>(sizes_le), sizeof sizes_le)) throw bad("its compressed data is cut short");
    const auto u32 = [&](int at) {
      return std::uint64_t(sizes_le[at]) | std::uint64_t(sizes_le[at + 1]) << 8 | std::uint64_t(sizes_le[at + 2]) << 16 |
             std::uint64_t(sizes_le[at + 3]) << 24;
    };
    const std::uint64_t compressed = u32(0), uncompressed = u32(4);
    const auto after_sizes = static_cast<std::uint64_t>(std::max<std::streamoff>(in.tellg(), 0));
    if (compressed > file_bytes - std::min(file_bytes, after_sizes) || uncompressed > 100 * compressed + 16) {
      throw bad("its compressed data claims " + std::to_string(compressed) + " bytes that expand to " +
                std::to_string(uncompressed) + ", which the " + std::to_string(file_bytes) + "-byte file and its " +
                std::to_string(points) + " points of " + std::to_string(point_bytes) + " bytes cannot be");
    }
    // PCL unpacks every point from the expanded block: one smaller than the points reads past it (found by
    // fuzz_pcd, a heap overflow in readBodyBinary).
    if (uncompressed != points * point_bytes) {
      throw bad("its compressed data expands to " + std::to_string(uncompressed) + " bytes, but its " +
                std::to_string(points) + " points of " + std::to_string(point_bytes) + " bytes need " +
                std::to_string(points * point_bytes));
    }
  }
  return points;
}

}  // namespace

ColorCloud load_pcd(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError("cannot read point cloud " + quoted(path) + ": no such file");
  }
  if (check_pcd_header(path) == 0) throw InputError("point cloud " + quoted(path) + " has no points");
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int status = -1;
  try {
    pcl::PCDReader reader;
    status = reader.read(path.string(), blob, origin, orientation, version);
  } catch (const std::bad_alloc&) {
    // Some malformed files still make PCL ask for more memory than there is (fuzz_pcd found one of 106 TB).
    throw InputError("cannot read point cloud " + quoted(path) + ": PCL could not allocate what the file asks for; "
                     "it is not a valid PCD file");
  } catch (const std::exception& e) {
    throw InputError("cannot read point cloud " + quoted(path) + ": " + e.what());
  }
  if (status < 0) throw InputError("cannot read point cloud " + quoted(path) + ": not a valid PCD file");
  for (const char* axis : {"x", "y", "z"}) {
    const pcl::PCLPointField* f = find_field(blob, axis);
    if (f == nullptr || f->datatype != pcl::PCLPointField::FLOAT32 || f->count != 1) {
      throw InputError("point cloud " + quoted(path) + " has no float32 field \"" + axis + "\"");
    }
  }
  if (static_cast<std::uint64_t>(blob.width) * blob.height == 0) {
    throw InputError("point cloud " + quoted(path) + " has no points");
  }
  ColorCloud cloud;
  if (find_field(blob, "rgb") != nullptr || find_field(blob, "rgba") != nullptr) {
    pcl::fromPCLPointCloud2(blob, cloud);
  } else {
    pcl::PointCloud<pcl::PointXYZ> xyz;
    pcl::fromPCLPointCloud2(blob, xyz);
    cloud.resize(xyz.width, xyz.height);
    for (std::size_t i = 0; i < xyz.size(); ++i) {
      pcl::PointXYZRGB& p = cloud[i];
      p.x = xyz[i].x;
      p.y = xyz[i].y;
      p.z = xyz[i].z;
      p.r = p.g = p.b = 0;
    }
    cloud.is_dense = xyz.is_dense;
  }
  return cloud;
}

void save_pcd(const std::filesystem::path& path, const ColorCloud& cloud, bool binary) {
  if (cloud.empty()) throw InputError("cannot write point cloud " + quoted(path) + ": the cloud has no points");
  int status = -1;
  try {
    pcl::PCDWriter writer;
    status = binary ? writer.writeBinary(path.string(), cloud) : writer.writeASCII(path.string(), cloud);
  } catch (const std::exception& e) {
    throw InputError("cannot write point cloud " + quoted(path) + ": " + e.what());
  }
  if (status < 0) throw InputError("cannot write point cloud " + quoted(path));
}

void save_mesh_ply(const std::filesystem::path& path, const pcl::PolygonMesh& mesh) {
  if (static_cast<std::uint64_t>(mesh.cloud.width) * mesh.cloud.height == 0) {
    throw InputError("cannot write mesh " + quoted(path) + ": the mesh has no vertices");
  }
  int status = -1;
  try {
    status = pcl::io::savePLYFile(path.string(), mesh);
  } catch (const std::exception& e) {
    throw InputError("cannot write mesh " + quoted(path) + ": " + e.what());
  }
  if (status < 0) throw InputError("cannot write mesh " + quoted(path));
}

ColorCloud cloud_from_depth(const cv::Mat& depth, const vision::PinholeIntrinsics& intrinsics, const cv::Mat& color) {
  intrinsics.validate();
  if (depth.empty()) throw InputError("cloud_from_depth: the depth image is empty");
  const int type = depth.type();
  if (type != CV_16UC1 && type != CV_32FC1) {
    throw InputError("cloud_from_depth: depth image of type " + cv::typeToString(type) +
                     ", expected CV_16UC1 (millimetres) or CV_32FC1 (metres)");
  }
  if (!color.empty()) {
    if (color.type() != CV_8UC3) {
      throw InputError("cloud_from_depth: colour image of type " + cv::typeToString(color.type()) +
                       ", expected CV_8UC3 (BGR)");
    }
    if (color.size() != depth.size()) {
      throw InputError("cloud_from_depth: colour image of " + std::to_string(color.cols) + "x" +
                       std::to_string(color.rows) + " px, expected the depth image's " + std::to_string(depth.cols) +
                       "x" + std::to_string(depth.rows));
    }
  }
  ColorCloud cloud;
  cloud.resize(static_cast<pcl::uindex_t>(depth.cols), static_cast<pcl::uindex_t>(depth.rows));
  cloud.is_dense = true;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      double z = 0.0;
      if (type == CV_16UC1) {
        z = depth.at<std::uint16_t>(v, u) * 1e-3;
      } else {
        z = depth.at<float>(v, u);
      }
      pcl::PointXYZRGB& p = cloud[static_cast<std::size_t>(v) * static_cast<std::size_t>(depth.cols) +
                                  static_cast<std::size_t>(u)];
      if (!color.empty()) {
        const cv::Vec3b& bgr = color.at<cv::Vec3b>(v, u);
        p.b = bgr[0];
        p.g = bgr[1];
        p.r = bgr[2];
      } else {
        p.r = p.g = p.b = 0;
      }
      if (!(std::isfinite(z) && z > 0.0)) {
        p.x = p.y = p.z = nan;
        cloud.is_dense = false;
        continue;
      }
      const Eigen::Vector3d q = intrinsics.deproject(u, v, z);
      p.x = static_cast<float>(q.x());
      p.y = static_cast<float>(q.y());
      p.z = static_cast<float>(q.z());
    }
  }
  return cloud;
}

nlohmann::json to_json(const CloudSegmentation& s) {
  const features::FeatureSchema schema = cloud_feature_schema();
  const auto vec = [](const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  nlohmann::json planes = nlohmann::json::array();
  for (const RemovedPlane& p : s.planes) {
    planes.push_back({{"coefficients", {p.coefficients[0], p.coefficients[1], p.coefficients[2], p.coefficients[3]}},
                      {"inliers", p.inliers}});
  }
  nlohmann::json objects = nlohmann::json::array();
  for (const CloudObject& o : s.objects) {
    nlohmann::json features = nlohmann::json::object();
    for (std::size_t k = 0; k < schema.size() && static_cast<Eigen::Index>(k) < o.features.size(); ++k) {
      features[schema[k].name] = o.features[static_cast<Eigen::Index>(k)];
    }
    nlohmann::json rotation = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) rotation.push_back({o.box.rotation(r, 0), o.box.rotation(r, 1), o.box.rotation(r, 2)});
    objects.push_back({{"index", o.index},
                       {"points", o.points},
                       {"voxels", o.voxels},
                       {"features", features},
                       {"centroid", vec(o.centroid)},
                       {"obb", {{"centre", vec(o.box.centre)}, {"rotation", rotation}, {"extents", vec(o.box.extents)}}},
                       {"at_gaze", o.at_gaze},
                       {"gaze_angle_rad", o.gaze_angle_rad},
                       {"mesh_triangles", o.mesh ? nlohmann::json(o.mesh->polygons.size()) : nlohmann::json(nullptr)}});
  }
  return {{"input_points", s.input_points},
          {"finite_points", s.finite_points},
          {"voxel_points", s.voxel_points},
          {"planes", planes},
          {"remaining_points", s.remaining_points},
          {"resolution_m", s.resolution_m},
          {"cluster_tolerance_m", s.cluster_tolerance_m},
          {"gaze_index", s.gaze_index ? nlohmann::json(*s.gaze_index) : nlohmann::json(nullptr)},
          {"objects", objects}};
}

ColorCloud load_cloud(const std::string& spec, std::optional<vision::PinholeIntrinsics>& intrinsics,
                      const std::string& color) {
  const std::string synthetic = "synthetic";
  if (spec.rfind(synthetic, 0) == 0) {
    SyntheticTabletopParams p;
    if (spec.size() > synthetic.size()) {
      if (spec[synthetic.size()] != ':') throw InputError("--cloud '" + spec + "': expected synthetic or synthetic:SEED");
      const auto seed = whole_number(std::string_view(spec).substr(synthetic.size() + 1));
      if (!seed) throw InputError("--cloud '" + spec + "': the seed after 'synthetic:' must be a non-negative integer");
      p.seed = *seed;
    }
    SyntheticTabletop scene = make_synthetic_tabletop(p);
    intrinsics = scene.intrinsics;
    return std::move(scene.cloud);
  }
  std::string ext = std::filesystem::path(spec).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".pcd") return load_pcd(spec);
  if (!intrinsics) throw InputError("--cloud '" + spec + "' is not a .pcd file: a depth image needs --intrinsics fx,fy,cx,cy");
  const cv::Mat depth = vision::read_depth_image(spec);
  try {
    return cloud_from_depth(depth, *intrinsics, color.empty() ? cv::Mat() : vision::read_image(color));
  } catch (const InputError& e) {
    throw InputError(fmt::format("--cloud '{}': {}", spec, e.what()));
  }
}

}  // namespace ris::cloud
