// Action recognition's discrepancy (thesis 6.1.2): Dynamic Time Warping of each feature separately with the
// L2 (here absolute-difference) local cost, the optimal path's accumulated cost normalized by N + M (Eq. 6.8),
// summed over the features (Eq. 6.9).
//
// The thesis' per-dimension sum is the default and the reference. Two documented options:
//  - a Sakoe–Chiba band: the path stays within window · max(N, M) columns (plus the slope M / N) of the
//    diagonal, which forbids pathological warps and costs O(N · band width);
//  - a joint multi-dimensional DTW, one warping path for all features with the Euclidean local cost, which
//    keeps the features' timing together (the per-dimension sum lets each feature warp on its own).
#pragma once

#include <Eigen/Core>

#include "ris/execution/feature_trajectory.h"

namespace ris::execution {

enum class DtwMode {
  per_dimension,  ///< Thesis Eq. 6.9: Σ over features of each feature's normalized DTW cost.
  joint,          ///< One path for all features, Euclidean local cost, normalized by N + M.
};

struct DtwParams {
  DtwMode mode = DtwMode::per_dimension;
  double window = 1.0;  ///< Sakoe–Chiba band half-width as a fraction of the longer sequence, in (0, 1]; 1 = none.
  void validate() const;
};

/// The normalized DTW cost of two 1-D sequences (Eq. 6.8), in O(N·M) time (O(N·w) with a band) and O(M) memory.
double dtw(const double* x, std::size_t n, const double* y, std::size_t m, double window = 1.0);
/// The same by the textbook recurrence over the full N × M accumulated cost matrix (cells outside the band
/// infinite): the reference for tests and the bench's baseline.
double dtw_reference(const double* x, std::size_t n, const double* y, std::size_t m, double window = 1.0);
/// The joint mode by the textbook recurrence (no band).
double dtw_joint_reference(const FeatureTrajectory& a, const FeatureTrajectory& b);

/// The discrepancy d of two trajectories with the same features (their times are ignored: DTW aligns the
/// samples). Throws InputError when the features differ or a trajectory is empty.
double discrepancy(const FeatureTrajectory& a, const FeatureTrajectory& b, const DtwParams& params = {});

}  // namespace ris::execution
