// The Feature Space's declared schema: what each scalar feature is, its unit, and how it is normalized.
//
// Conventions (stated once for the whole project):
//  - Raw features are in the units of the schema (pixels, degrees, metres, ...), as the sensor measured them.
//  - The normalized space maps a linear feature with range [lo, hi] to [0, 1] by (x - lo) / (hi - lo).
//  - A periodic feature (hue) with period hi - lo is embedded as two coordinates
//        (cos θ, sin θ) / (2π),   θ = 2π (x - lo) / (hi - lo),
//    so that its chord length in the normalized space approximates the arc length in the same [0, 1] units:
//    a red at 0° and a red at 179° (OpenCV hue, period 180) are neighbours. Each periodic feature adds one
//    dimension to the normalized space, placed right after its raw position.
//  - All distances, ω_max and Θ_min of the predictors are expressed in the normalized space.
#pragma once

#include <Eigen/Core>
#include <cassert>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace ris::features {

/// One scalar feature of the Feature Space.
struct FeatureDef {
  std::string name;       ///< Unique name, e.g. "centroid_x".
  std::string unit;       ///< Unit of the raw value, e.g. "px", "deg"; empty when dimensionless.
  double lo = 0.0;        ///< Raw value mapped to 0 in the normalized space.
  double hi = 1.0;        ///< Raw value mapped to 1; must be > lo. For a periodic feature, hi - lo is the period.
  bool periodic = false;  ///< True for angles such as hue: lo and hi are the same point.
};

/// An ordered list of FeatureDef: feature i of every push is described by entry i.
class FeatureSchema {
 public:
  FeatureSchema() = default;
  /// Throws InputError on a duplicate or empty name, a non-finite bound or hi <= lo.
  explicit FeatureSchema(std::vector<FeatureDef> defs);

  /// n features named f0..f{n-1}, dimensionless, range [0, 1] (normalization is the identity).
  static FeatureSchema identity(std::size_t n);

  std::size_t size() const { return defs_.size(); }
  bool empty() const { return defs_.empty(); }
  /// Dimension of the normalized space: size() plus one per periodic feature.
  std::size_t normalized_size() const { return normalized_size_; }
  const FeatureDef& operator[](std::size_t i) const {
    assert(i < defs_.size());
    return defs_[i];
  }
  const std::vector<FeatureDef>& defs() const { return defs_; }
  std::optional<std::size_t> index_of(const std::string& name) const;
  /// True when some feature is periodic.
  bool has_periodic() const { return normalized_size_ != defs_.size(); }

  /// This schema with identity entries f{size()}..f{n-1} appended (n >= size()).
  FeatureSchema extended(std::size_t n) const;

  /// The sub-schema of the named features, in the order given. Throws InputError naming an unknown feature and
  /// listing the schema's.
  FeatureSchema select(const std::vector<std::string>& names) const;
  /// The values of the named features of `values` (laid out by this schema), in the order given. Throws
  /// InputError when `values` has not size() entries or a name is unknown.
  Eigen::VectorXd select(const Eigen::Ref<const Eigen::VectorXd>& values, const std::vector<std::string>& names) const;

  /// Maps a raw feature vector of length size() into `out` (length normalized_size()).
  void normalize(const Eigen::Ref<const Eigen::VectorXd>& raw, Eigen::Ref<Eigen::VectorXd> out) const;
  Eigen::VectorXd normalize(const Eigen::Ref<const Eigen::VectorXd>& raw) const;
  /// Inverse of normalize(). A periodic pair whose radius is ~0 (no defined angle, e.g. the average of
  /// opposite hues) maps to lo; its index is appended to `undefined_angles` when given.
  Eigen::VectorXd denormalize(const Eigen::Ref<const Eigen::VectorXd>& z,
                              std::vector<std::size_t>* undefined_angles = nullptr) const;
  bool operator==(const FeatureSchema& other) const;

  nlohmann::json to_json() const;
  /// Throws InputError naming the bad field.
  static FeatureSchema from_json(const nlohmann::json& j);

 private:
  std::vector<std::size_t> indices_of(const std::vector<std::string>& names) const;
  std::vector<FeatureDef> defs_;
  std::size_t normalized_size_ = 0;
};

}  // namespace ris::features
