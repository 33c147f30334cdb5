#include "ris/execution/feature_trajectory.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ris/core/error.h"

namespace ris::execution {

void FeatureTrajectory::validate(const std::string& what) const {
  if (times.size() != std::size_t(values.rows()))
    throw InputError(fmt::format("{}: {} times for {} samples", what, times.size(), values.rows()));
  if (times.size() < 2) throw InputError(fmt::format("{}: {} samples; at least 2 are needed", what, times.size()));
  if (values.cols() < 1) throw InputError(fmt::format("{}: no features", what));
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (!std::isfinite(times[k])) throw InputError(fmt::format("{}: time {} is not finite", what, k));
    if (k > 0 && !(times[k] > times[k - 1]))
      throw InputError(fmt::format("{}: time {} ({} s) does not follow {} s", what, k, times[k], times[k - 1]));
  }
  if (!values.allFinite()) {
    for (Eigen::Index r = 0; r < values.rows(); ++r)
      for (Eigen::Index c = 0; c < values.cols(); ++c)
        if (!std::isfinite(values(r, c)))
          throw InputError(fmt::format("{}: feature {} of sample {} is not finite", what, c, r));
  }
}

FeatureTrajectory FeatureTrajectory::rescaled() const {
  validate();
  FeatureTrajectory out;
  out.values = values;
  const double t0 = times.front(), span = duration();
  for (double t : times) out.times.push_back((t - t0) / span);
  out.times.back() = 1.0;
  return out;
}

Eigen::VectorXd FeatureTrajectory::at(double t) const {
  if (times.empty()) throw InputError("trajectory: empty");
  if (t <= times.front()) return values.row(0).transpose();
  if (t >= times.back()) return values.row(values.rows() - 1).transpose();
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  const auto k = Eigen::Index(it - times.begin());
  const double a = (t - times[std::size_t(k - 1)]) / (times[std::size_t(k)] - times[std::size_t(k - 1)]);
  return ((1.0 - a) * values.row(k - 1) + a * values.row(k)).transpose();
}

FeatureTrajectory FeatureTrajectory::resampled(int count) const {
  validate();
  if (count < 2) throw InputError(fmt::format("trajectory: {} samples asked; at least 2", count));
  FeatureTrajectory out;
  out.values.resize(count, values.cols());
  for (int k = 0; k < count; ++k) {
    const double t = times.front() + duration() * k / (count - 1);
    out.times.push_back(t);
    out.values.row(k) = at(t).transpose();
  }
  return out;
}

nlohmann::json FeatureTrajectory::to_json() const {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < values.rows(); ++r) rows.push_back(std::vector<double>(values.row(r).begin(), values.row(r).end()));
  return {{"times", times}, {"values", rows}};
}

FeatureTrajectory FeatureTrajectory::from_json(const nlohmann::json& j) {
  FeatureTrajectory t;
  try {
    t.times = j.at("times").get<std::vector<double>>();
    const auto& rows = j.at("values");
    if (!rows.is_array()) throw InputError("trajectory: 'values' must be an array of rows");
    const std::size_t n = rows.empty() ? 0 : rows[0].size();
    t.values.resize(Eigen::Index(rows.size()), Eigen::Index(n));
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const auto row = rows[r].get<std::vector<double>>();
      if (row.size() != n) throw InputError(fmt::format("trajectory: row {} has {} features, row 0 has {}", r, row.size(), n));
      for (std::size_t c = 0; c < n; ++c) t.values(Eigen::Index(r), Eigen::Index(c)) = row[c];
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("trajectory: ") + e.what());
  }
  t.validate();
  return t;
}

}  // namespace ris::execution
