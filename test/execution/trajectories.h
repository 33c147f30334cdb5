// Feature trajectories for the execution tests.
#pragma once

#include <cmath>
#include <random>

#include "ris/execution/feature_trajectory.h"

namespace ris::execution {

// A circle traced `loops` times in `seconds`, sampled at `hz`, with Gaussian noise.
inline FeatureTrajectory circle(double seconds, double hz, double radius, int loops, double noise, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, noise);
  FeatureTrajectory t;
  const int count = int(seconds * hz) + 1;
  t.values.resize(count, 3);
  for (int k = 0; k < count; ++k) {
    const double s = double(k) / (count - 1), a = 2 * M_PI * loops * s;
    t.times.push_back(10.0 + s * seconds);  // any start time
    t.values.row(k) << radius * std::cos(a) + n(rng), radius * std::sin(a) + n(rng), 0.4 + n(rng);
  }
  return t;
}

}  // namespace ris::execution
