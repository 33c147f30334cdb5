// Action generalization (thesis 6.1.1): time rescaling of each repetition to [0, 1], averaging in temporal
// intervals (one per second of the repetitions' mean duration), and interpolation through the interval means
// with the linear radial basis function φ(r) = r: f(t) = Σ w_i |t − t_i|, the weights solving the N × N
// system of Eq. 6.5 (one right-hand side per feature).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include "ris/core/config.h"
#include "ris/execution/feature_trajectory.h"

namespace ris::execution {

/// Before the first interval centre and after the last, the linear RBF extrapolates linearly (slope −Σw_i
/// before, +Σw_i after: the thesis' f, which can run far from the data near t = 0 and 1), or ris holds the end
/// means.
enum class Ends { rbf, hold };
inline constexpr auto kEnds = config::enum_table<Ends>({{"hold", Ends::hold}, {"rbf", Ends::rbf}});

struct GeneralizeParams {
  double interval_s = 1.0;   ///< One temporal interval per this many seconds of mean duration (thesis: 1 s).
  int min_intervals = 2;     ///< At least this many intervals, so short actions still have a start and an end.
  Ends ends = Ends::hold;    ///< ris' default; Ends::rbf is the thesis' Eq. 6.4 everywhere.
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("interval_s", interval_s)("min_intervals", min_intervals)("ends", ends, kEnds);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static GeneralizeParams from_json(const nlohmann::json& j, const std::string& path = "generalize") {
    return config::from_json<GeneralizeParams>(j, path);
  }
};

class Generalization {
 public:
  Generalization() = default;
  /// Interpolates through `centres` (normalized times in [0, 1], increasing) and `means` (one row each).
  Generalization(std::vector<double> centres, Eigen::MatrixXd means, double mean_duration_s, Ends ends = Ends::hold);

  /// The generalized features at normalized time t ∈ [0, 1] (Eq. 6.4; outside the centres as `ends` says).
  Eigen::VectorXd operator()(double t) const;
  /// `count` samples at uniform normalized times over [0, 1].
  FeatureTrajectory sample(int count) const;

  const std::vector<double>& centres() const { return centres_; }  ///< Interval centres, normalized time.
  const Eigen::MatrixXd& means() const { return means_; }          ///< Interval means (rows), the known points.
  const Eigen::MatrixXd& weights() const { return weights_; }      ///< w_i per feature (rows i, columns features).
  double mean_duration_s() const { return mean_duration_s_; }
  Ends ends() const { return ends_; }
  Eigen::Index features() const { return means_.cols(); }
  bool empty() const { return centres_.empty(); }

  nlohmann::json to_json() const;
  static Generalization from_json(const nlohmann::json& j);

 private:
  std::vector<double> centres_;
  Eigen::MatrixXd means_, weights_;
  double mean_duration_s_ = 0.0;
  Ends ends_ = Ends::hold;
};

/// Generalizes the repetitions of one action (at least one; all with the same features). Throws InputError on
/// inconsistent or invalid repetitions, or an interval that no repetition has a sample in.
Generalization generalize(const std::vector<FeatureTrajectory>& repetitions, const GeneralizeParams& params = {});

}  // namespace ris::execution
