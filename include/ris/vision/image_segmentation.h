// Object segmentation in 2D camera images (thesis 4.1.1) and feature extraction per object (4.1.3).
//
// Pipeline: binary mask by one of three methods → morphological closing sized as a percentage of the image →
// external contours → minimum area and maximum count → per object, the filled contour's pixels give the
// area, centroid and colour statistics, the contour gives the geometry (image_features.h). With depth and
// intrinsics the centroid is lifted to the camera frame, and with O_H_CCD to the robot frame (camera.h).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include "ris/core/config.h"
#include "ris/features/feature_schema.h"
#include "ris/features/names.h"
#include "ris/features/scene_object.h"
#include "ris/vision/color.h"
#include "ris/vision/frame.h"

namespace ris::vision {

enum class SegmentationMethod {
  rgb_subtraction,  ///< (1) one RGB layer minus another (e.g. B − G for blue), then a band pass or reject.
  hsv_hue,          ///< (2) band pass or reject on the hue layer.
  canny,            ///< (3) Canny edges: hollow objects whose external contours are filled.
  depth,            ///< Beyond the thesis, for RGB-D frames: the pixels standing above the dominant plane of
                    ///< the depth image (the table), found by RANSAC. Independent of colour and lighting.
};
inline constexpr auto kSegmentationMethods = config::enum_table<SegmentationMethod>(
    {{"rgb", SegmentationMethod::rgb_subtraction}, {"hsv", SegmentationMethod::hsv_hue},
     {"canny", SegmentationMethod::canny}, {"depth", SegmentationMethod::depth}});
/// "rgb", "hsv", "canny" or "depth"; throws InputError otherwise.
SegmentationMethod parse_segmentation_method(const std::string& name);
std::string to_string(SegmentationMethod m);

enum class Band {
  pass,    ///< Keep the pixels inside [lo, hi] (the objects' colour is known).
  reject,  ///< Keep the pixels outside [lo, hi] (the background's colour is known).
};
inline constexpr auto kBands = config::enum_table<Band>({{"pass", Band::pass}, {"reject", Band::reject}});

enum class Channel { red, green, blue };
inline constexpr auto kChannels =
    config::enum_table<Channel>({{"red", Channel::red}, {"green", Channel::green}, {"blue", Channel::blue}});

struct RgbSubtractionParams {
  Channel plus = Channel::blue;    ///< The layer of highest relevance (blue to find blue).
  Channel minus = Channel::green;  ///< The layer subtracted from it; the difference saturates at 0.
  double lo = 50.0;                ///< Lower band edge of the difference, in 8-bit levels [0, 255].
  double hi = 255.0;               ///< Upper band edge [0, 255], >= lo.
  Band band = Band::pass;

  template <class V>
  void fields(V& v) {
    v("plus", plus, kChannels)("minus", minus, kChannels)("lo", lo)("hi", hi)("band", band, kBands);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static RgbSubtractionParams from_json(const nlohmann::json& j, const std::string& path = "rgb") {
    return config::from_json<RgbSubtractionParams>(j, path);
  }
};

struct HsvHueParams {
  double lo_deg = 200.0;        ///< Lower hue edge [deg, 0..360]. lo > hi wraps through red (e.g. 340..20).
  double hi_deg = 260.0;        ///< Upper hue edge [deg, 0..360].
  Band band = Band::pass;
  double min_saturation = 0.0;  ///< Pixels below this saturation [0, 255] are background whatever their hue.
                                ///< The thesis filters on hue alone (0); greys and white have no hue, so a
                                ///< real photograph usually wants ~60.
  double min_value = 0.0;       ///< Pixels below this value [0, 255] are background (hue is noise in the dark).

  template <class V>
  void fields(V& v) {
    v("lo_deg", lo_deg)("hi_deg", hi_deg)("band", band, kBands)("min_saturation", min_saturation)("min_value", min_value);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static HsvHueParams from_json(const nlohmann::json& j, const std::string& path = "hsv") {
    return config::from_json<HsvHueParams>(j, path);
  }
};

struct CannyParams {
  double low_threshold = 50.0;    ///< Hysteresis thresholds on the gradient magnitude [8-bit levels].
  double high_threshold = 150.0;
  int aperture = 3;               ///< Sobel aperture: 3, 5 or 7.
  double blur_sigma_px = 1.0;     ///< Gaussian pre-blur [px]; 0 disables it.
  /// The edges of each of B, G and R, joined, instead of the grey image's: an edge between two colours of one
  /// grey level (lime ink on a grey table) is found too; three times the work.
  bool colour = false;

  template <class V>
  void fields(V& v) {
    v("low_threshold", low_threshold)("high_threshold", high_threshold)("aperture", aperture)("blur_sigma_px", blur_sigma_px)(
        "colour", colour);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static CannyParams from_json(const nlohmann::json& j, const std::string& path = "canny") {
    return config::from_json<CannyParams>(j, path);
  }
};

/// The depth method: objects are what stands on the support plane. Needs a depth image and intrinsics.
struct DepthPlaneParams {
  double min_height_m = 0.002;     ///< Pixels at least this far above the plane are foreground [m].
  double max_height_m = 2.0;       ///< ... and at most this far [m] (drops what hangs near the camera).
  double inlier_m = 0.001;         ///< RANSAC inlier distance to the plane [m] (rendered depth is exact; a Kinect
                                   ///< wants ~0.01 with min_height_m ~0.015).
  int iterations = 200;            ///< RANSAC hypotheses [count].
  int stride_px = 4;               ///< The plane is fitted on every stride-th pixel in both directions [px].
  unsigned long long seed = 1;     ///< RANSAC's random draws.
  /// Before the plane and the heights: each reading replaced by the mean of the readings in the window of
  /// 2·smoothing_px + 1 pixels around it (pixels without one left out; none when fewer than half the window has
  /// one). A structured-light sensor's depth is noisy per pixel and quantized; the mean averages both down
  /// (0 = the readings as they are) [px].
  int smoothing_px = 0;
  /// Depth finds the objects, colour outlines them: within this many pixels of each object's depth outline,
  /// a pixel belongs to the object when its colour is nearer the object's mean colour than the mean colour of
  /// the plane around it, and it joins through such pixels (0 = the depth outline as it is) [px]. Smoothed
  /// depth blurs a thin object's edge inward, and a sensor that reads little on dark surfaces erodes a dark
  /// object further; the colour edge is sharp.
  int colour_outline_px = 0;

  template <class V>
  void fields(V& v) {
    v("min_height_m", min_height_m)("max_height_m", max_height_m)("inlier_m", inlier_m)("iterations", iterations)(
        "stride_px", stride_px)("seed", seed)("smoothing_px", smoothing_px)("colour_outline_px", colour_outline_px);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static DepthPlaneParams from_json(const nlohmann::json& j, const std::string& path = "depth") {
    return config::from_json<DepthPlaneParams>(j, path);
  }
};

enum class Morphology {
  closing,  ///< Dilation then erosion: fills gaps and closes Canny's edge rings. ris' default.
  opening,  ///< Erosion then dilation: removes specks. (The thesis says "closing (an erosion followed by
            ///< a dilation)"; the parenthesis describes this operation, so both exist.)
  none,
};
inline constexpr auto kMorphologies = config::enum_table<Morphology>(
    {{"closing", Morphology::closing}, {"opening", Morphology::opening}, {"none", Morphology::none}});

struct SegmentationParams {
  SegmentationMethod method = SegmentationMethod::rgb_subtraction;
  RgbSubtractionParams rgb;
  HsvHueParams hsv;
  CannyParams canny;
  DepthPlaneParams depth;
  Morphology morphology = Morphology::closing;
  double kernel_percent = 1.0;   ///< Structuring element width/height as a percentage of the image width/height
                                 ///< (thesis 4.1.1), rounded to the nearest odd pixel count (at least 1).
  double min_area_px = 50.0;     ///< Objects with fewer pixels are dropped [px].
  std::size_t max_objects = 0;   ///< Keep at most this many, the largest first; 0 keeps all.
  HueStatistics hue_statistics = HueStatistics::circular;
  /// Objects whose mean chroma (max − min of R, G, B) is below this are grey, hue 0 (ColorAccumulator) [DN,
  /// 0..255]. 24 (9 % of full scale) is above what a camera's white balance tints white and black by (a few DN,
  /// up to about 20 for white) and far below a coloured token's (about 200); 0 keeps every object's hue (the
  /// thesis' definition).
  double grey_chroma = 24.0;

  /// Throws InputError naming the first bad field and its value.
  void validate() const;
  template <class V>
  void fields(V& v) {
    v("method", method, kSegmentationMethods)("rgb", rgb)("hsv", hsv)("canny", canny)("depth", depth)(
        "morphology", morphology, kMorphologies)("kernel_percent", kernel_percent)("min_area_px", min_area_px)(
        "max_objects", max_objects)("hue_statistics", hue_statistics, kHueStatistics)("grey_chroma", grey_chroma);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  /// Reads the fields present, keeps the defaults of the others; throws InputError on an unknown or bad field.
  static SegmentationParams from_json(const nlohmann::json& j, const std::string& path = "segmentation") {
    return config::from_json<SegmentationParams>(j, path);
  }
};

/// One segmented object.
struct ImageObject {
  Eigen::VectorXd features;          ///< The 23 features in image_feature_schema() order and units.
  std::vector<cv::Point> contour;    ///< External contour, every boundary pixel [px].
  cv::RotatedRect box;               ///< Minimum-area rectangle of the contour [px, deg as OpenCV gives it].
  Eigen::Vector2d pixel;             ///< Centroid (u, v) [px]; equals features[kCentroidX], [kCentroidY].
  std::optional<double> depth_m;     ///< Median depth of the object's pixels with a reading [m].
  /// The object's area on the plane facing the camera at depth_m: area · depth_m² / (fx · fy) [m²] (depth +
  /// intrinsics). Unlike the pixel area it does not change with the distance to the camera.
  std::optional<double> metric_area_m2;
  std::optional<Eigen::Vector3d> camera;  ///< Centroid in the camera frame [m] (depth + intrinsics).
  std::optional<Eigen::Vector3d> robot;   ///< Centroid in the robot frame [m] (+ robot_from_camera).
  bool touches_border = false;       ///< The object reaches the image edge, so it may be cut off.
};

/// The objects of one frame, largest first.
struct ImageSegmentation {
  int width = 0, height = 0;
  std::vector<ImageObject> objects;  ///< Empty when the frame shows no object: a normal result.
  /// The object at the centre of the gaze: of the objects kept (after max_objects), the one whose centroid is
  /// nearest the image centre. This is the object a "this is ..." push grounds.
  std::optional<std::size_t> gaze;
  /// Canny only: edges of at least min_area_px that enclose no pixel (open contours: a crease, a shadow's
  /// edge). They are no objects, since their area would be half their edge pixels and their solidity about 0.
  std::size_t open_contours = 0;
};

/// The features an object can be grounded on: the 24 image features (image_feature_schema()) and, beyond the
/// thesis, "metric_area" [m², range 0 to 0.01: tabletop objects up to 10 cm × 10 cm]. That one is the thesis'
/// "area/distance ratio" of the Token Test (7.5) made exact for a pinhole camera, whose apparent area falls with
/// the square of the distance: a token shown at any distance keeps its size.
features::FeatureSchema object_feature_schema(int width, int height);

/// The names of the object features a store works in: its schema's names when they are all object features
/// (object_feature_schema()), all of them when the schema is empty. Throws InputError when a feature is neither
/// (the store was taught from another sensor).
std::vector<std::string> object_feature_subset(const features::FeatureSchema& store_schema);

/// The named features (object_feature_schema() names, in the order given) of object `k` of `seg`. Throws
/// InputError naming an unknown feature, or metric_area for an object seen without depth and intrinsics.
Eigen::VectorXd object_features(const ImageSegmentation& seg, std::size_t k, const std::vector<std::string>& names);
/// Whether object `k` of `seg` was seen with every named feature measured (metric_area needs its depth and the
/// camera intrinsics): an object without them is an expected outcome, not an error, for a caller choosing among
/// what it sees.
bool has_features(const ImageSegmentation& seg, std::size_t k, const std::vector<std::string>& names);

/// The objects of `seg` as recognition candidates, labelled "#k" (k: the object's index in `seg`): their named
/// features (object_feature_schema() names, in the order given) and robot-frame positions. An object seen
/// without every named feature (has_features), or without a robot-frame position when `need_position`, is left
/// out; `kept` (when given) receives the indices of the objects kept. Throws InputError naming an unknown feature.
std::vector<features::SceneObject> scene_objects(const ImageSegmentation& seg, const std::vector<std::string>& names,
                                                 bool need_position = false, std::vector<std::size_t>* kept = nullptr);

/// Segments frames one after another, reusing its working images (the masks, the HSV and grey images), so a
/// stream does not allocate per frame. Not thread-safe: use one segmenter per thread. Movable, not copyable
/// (copies would share the working images).
class ImageSegmenter {
 public:
  /// Throws InputError when `params` is invalid.
  explicit ImageSegmenter(SegmentationParams params = {});
  ImageSegmenter(const ImageSegmenter&) = delete;
  ImageSegmenter& operator=(const ImageSegmenter&) = delete;
  ImageSegmenter(ImageSegmenter&&) = default;
  ImageSegmenter& operator=(ImageSegmenter&&) = default;
  const SegmentationParams& params() const { return params_; }

  /// Segments one frame. Throws InputError on an empty image, a type other than CV_8UC3, or a depth image whose
  /// size or type does not fit; the depth method also on a frame without depth or intrinsics.
  ImageSegmentation segment(const Frame& frame);
  ImageSegmentation segment(const cv::Mat& bgr);
  void segment(const Frame& frame, ImageSegmentation& out);

  /// The binary mask of the last frame, after morphology (CV_8UC1, 255 = foreground).
  const cv::Mat& mask() const { return mask_; }
  /// The depth method's support plane of the last frame in the camera frame: n·p + d = 0, |n| = 1, the camera
  /// on the positive side (so n·p + d is the height above the plane) [m]. Empty before a depth segmentation or
  /// when no plane was found (then the frame has no objects).
  const std::optional<Eigen::Vector4d>& support_plane() const { return plane_; }

 private:
  void make_mask(const Frame& frame);
  void make_depth_mask(const Frame& frame);
  void close_or_open(cv::Size size);
  void outline_by_colour(const cv::Mat& bgr);
  SegmentationParams params_;
  cv::Mat mask_, work_, hsv_, gray_, region_, kernel_, edges_;
  cv::Mat depth_m_, valid_, depth_sum_, valid_sum_;  ///< The depth method's smoothing.
  cv::Mat labels_, stats_, centroids_, object_, near_, far_, allowed_, grown_;  ///< ... and its colour outline.
  cv::Size kernel_for_;
  std::vector<std::vector<cv::Point>> contours_;
  std::vector<float> depths_;
  std::vector<Eigen::Vector3d> samples_;
  std::optional<Eigen::Vector4d> plane_;
};

/// JSON of one frame's result: {"width", "height", "gaze", "objects": [{"index", "features": {name: value},
/// "pixel", "depth_m", "camera", "robot", "touches_border", "box": {...}}]}.
nlohmann::json to_json(const ImageSegmentation& seg);

/// The colour a transparent pixel shows when an image with an alpha channel is read: white, as on a page.
inline constexpr std::uint8_t kAlphaBackground = 255;

/// Reads an image file into a CV_8UC3 BGR frame. Greyscale images are converted; an image with an alpha channel
/// (or a PNG palette with transparency) is composited over kAlphaBackground, so a transparent pixel is white
/// whatever colour it stores. Throws InputError naming the path when it is missing, unreadable or empty.
cv::Mat read_image(const std::string& path);
/// Whether the file at `path` may hold transparency: a PNG of colour type 4 or 6 or with a tRNS chunk, or a
/// TIFF or WebP file (which read_image decodes with its alpha to find out). False for JPEG, BMP and the rest.
bool may_have_alpha(const std::string& path);
/// Reads a depth image as stored: CV_16UC1 in millimetres (an RGB-D camera's 16-bit PNG) or CV_32FC1 in metres
/// (e.g. a float TIFF or EXR). Throws InputError naming the path when it is missing, unreadable, empty or of
/// another type (a colour image is not a depth image).
cv::Mat read_depth_image(const std::string& path);

}  // namespace ris::vision
