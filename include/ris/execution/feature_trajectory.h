// Continuous Goal-Directed Actions (thesis 6.1): an action is the trajectory its effects trace in an object's
// feature space. A FeatureTrajectory is one such trace: samples of n features at increasing times.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

namespace ris::execution {

struct FeatureTrajectory {
  std::vector<double> times;   ///< Sample times [s], strictly increasing.
  Eigen::MatrixXd values;      ///< One row per sample, one column per feature (the features' units).

  std::size_t samples() const { return times.size(); }
  Eigen::Index features() const { return values.cols(); }
  double duration() const { return times.empty() ? 0.0 : times.back() - times.front(); }
  /// Throws InputError naming the problem: sizes that disagree, fewer than 2 samples, times not increasing,
  /// non-finite values.
  void validate(const std::string& what = "trajectory") const;
  /// The same samples with time rescaled to [0, 1] (thesis 6.1.1, "Time Rescaling").
  FeatureTrajectory rescaled() const;
  /// Linear interpolation of the features at `t` (held outside the sampled times).
  Eigen::VectorXd at(double t) const;
  /// `count` samples at uniform times over [times.front(), times.back()].
  FeatureTrajectory resampled(int count) const;

  nlohmann::json to_json() const;
  static FeatureTrajectory from_json(const nlohmann::json& j);
};

}  // namespace ris::execution
