#include "ris/inference/word_model.h"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <random>

using namespace ris::inference;

TEST(WordModel, LineIn2DHasVerticalNormal) {
  // Points on y = 2: the invariant is y, so the normal is (0, 1) and b = 2.
  Eigen::MatrixXd x(4, 2);
  x << 0, 2, 1, 2, 3, 2, 6, 2;
  const Hyperplane h = fit_hyperplane(compute_stats(x));
  EXPECT_NEAR(h.normal[0], 0.0, 1e-12);
  EXPECT_NEAR(h.normal[1], 1.0, 1e-12);
  EXPECT_NEAR(h.offset, 2.0, 1e-12);
  EXPECT_NEAR(h.centre[0], 2.5, 1e-12);
  EXPECT_EQ(h.null_dimension, 1u);
}

TEST(WordModel, TiltedPlaneIn3D) {
  // Points on x + y + z = 3 spread in two directions: normal (1,1,1)/√3, b = √3.
  Eigen::MatrixXd x(5, 3);
  x << 1, 1, 1, 2, 1, 0, 0, 2, 1, 1, 0, 2, 3, 0, 0;
  const Hyperplane h = fit_hyperplane(compute_stats(x));
  const double s = 1.0 / std::sqrt(3.0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(h.normal[i], s, 1e-9);
  EXPECT_NEAR(h.offset, 3.0 * s, 1e-9);
}

TEST(WordModel, EigenvaluesDescendingAndCovariancePopulation) {
  Eigen::MatrixXd x(2, 2);
  x << 0, 0, 2, 0;  // variance 1 along x (population), 0 along y
  const PointStats s = compute_stats(x);
  EXPECT_NEAR(s.eigenvalues[0], 1.0, 1e-12);
  EXPECT_NEAR(s.eigenvalues[1], 0.0, 1e-12);
  EXPECT_NEAR(s.covariance(0, 0), 1.0, 1e-12);
}

TEST(WordModel, OneSampleGivesFirstAxisAndFlagsAmbiguity) {
  Eigen::MatrixXd x(1, 4);
  x << 0.1, 0.2, 0.3, 0.4;
  const Hyperplane h = fit_hyperplane(compute_stats(x));
  EXPECT_EQ(h.null_dimension, 4u);
  EXPECT_TRUE(h.ambiguous());
  EXPECT_NEAR(h.normal[0], 1.0, 1e-12);
  EXPECT_NEAR(h.normal.tail(3).norm(), 0.0, 1e-12);
  EXPECT_NEAR(h.offset, 0.1, 1e-12);
}

TEST(WordModel, FewerSamplesThanDimensionsIsDeterministicAndOrthogonalToTheData) {
  // Two samples in 3D: the smallest eigenvalue (0) has a 2-dimensional eigenspace.
  Eigen::MatrixXd x(2, 3);
  x << 0, 0, 0, 1, 1, 0;
  const Hyperplane a = fit_hyperplane(compute_stats(x));
  const Hyperplane b = fit_hyperplane(compute_stats(x));
  EXPECT_EQ(a.null_dimension, 2u);
  EXPECT_TRUE(a.normal.isApprox(b.normal));
  EXPECT_NEAR(a.normal.norm(), 1.0, 1e-12);
  // The normal must be orthogonal to the direction the samples span.
  EXPECT_NEAR(a.normal.dot(Eigen::Vector3d(1, 1, 0).normalized()), 0.0, 1e-12);
  // Among the null space, the z axis is contained exactly: it wins.
  EXPECT_NEAR(std::abs(a.normal[2]), 1.0, 1e-12);
}

TEST(WordModel, IdenticalSamplesDoNotProduceNaN) {
  Eigen::MatrixXd x = Eigen::MatrixXd::Constant(5, 3, 0.7);
  const Hyperplane h = fit_hyperplane(compute_stats(x));
  EXPECT_TRUE(h.normal.allFinite());
  EXPECT_TRUE(std::isfinite(h.offset));
  EXPECT_EQ(h.null_dimension, 3u);
}

TEST(WordModel, HypersphereTestFollowsEq519) {
  Eigen::MatrixXd x(4, 2);
  x << 1, 0, -1, 0, 0, 1, 0, -1;  // isotropic: eigenvalues 0.5, 0.5
  const PointStats iso = compute_stats(x);
  EXPECT_TRUE(is_hypersphere(iso, 0.01));
  EXPECT_FALSE(is_hypersphere(iso, 0.0));  // Θ_min = 0 makes every word a plane
  Eigen::MatrixXd y(2, 2);
  y << 0, 0, 2, 0;  // eigenvalues 1, 0
  EXPECT_FALSE(is_hypersphere(compute_stats(y), 0.5));
  EXPECT_TRUE(is_hypersphere(compute_stats(y), 1.5));
}

TEST(WordModel, SignConventionMakesLargestComponentPositive) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::MatrixXd x = Eigen::MatrixXd::NullaryExpr(30, 5, [&] { return g(rng); });
    const PointStats s = compute_stats(x);
    for (Eigen::Index c = 0; c < 5; ++c) {
      Eigen::Index i;
      s.eigenvectors.col(c).cwiseAbs().maxCoeff(&i);
      EXPECT_GT(s.eigenvectors(i, c), 0.0);
    }
  }
}

TEST(WordModel, SmallestEigenMatchesTheFullDecomposition) {
  std::mt19937_64 rng(13);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 23;
    const int p = n + 1 + trial % 50;
    // Anisotropic clouds: per-axis scales spread over two decades, then a random rotation.
    Eigen::MatrixXd x = Eigen::MatrixXd::NullaryExpr(p, n, [&] { return g(rng); });
    for (int k = 0; k < n; ++k) x.col(k) *= std::pow(10.0, -2.0 * k / n);
    const Eigen::MatrixXd rot = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return g(rng); }).householderQr().householderQ();
    x = x * rot;
    const PointStats s = compute_stats(x);
    const SmallestEigen e = smallest_eigen(s.covariance);
    ASSERT_EQ(e.basis.cols(), 1) << "trial " << trial;
    EXPECT_NEAR(e.value, s.eigenvalues[n - 1], 1e-12 * s.eigenvalues[0]) << "trial " << trial;
    const double gap = (s.eigenvalues[n - 2] - s.eigenvalues[n - 1]) / s.eigenvalues[0];
    if (gap > 1e-3) {
      EXPECT_NEAR(std::abs(e.basis.col(0).dot(s.eigenvectors.col(n - 1))), 1.0, 1e-9) << "trial " << trial;
    }
  }
}

TEST(WordModel, SmallestEigenFindsMultiplicity) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(4, 4);
  c.diagonal() << 3.0, 2.0, 0.5, 0.5;
  const SmallestEigen e = smallest_eigen(c);
  EXPECT_NEAR(e.value, 0.5, 1e-12);
  ASSERT_EQ(e.basis.cols(), 2);
  // The basis spans axes 2 and 3.
  EXPECT_NEAR(e.basis.topRows(2).norm(), 0.0, 1e-12);
}

TEST(WordModel, SmallestEigenIsRightForTinyGaps) {
  // λ2 − λ1 between 1e-9 and 1e-6 of the largest eigenvalue: close enough to defeat a coarse shift, too far
  // apart to count as one multiple eigenvalue (tolerance 1e-9).
  std::mt19937_64 rng(17);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 3 + trial % 6;
    const double gap = std::pow(10.0, -6.0 - 2.9 * (trial % 30) / 29.0);  // 1e-6 .. ~1.3e-9
    Eigen::VectorXd values = Eigen::VectorXd::LinSpaced(n, 1.0, 0.5);
    values[n - 1] = 0.1;
    values[n - 2] = 0.1 + 2.0 * gap;
    const Eigen::MatrixXd q = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return g(rng); }).householderQr().householderQ();
    const Eigen::MatrixXd c = q * values.asDiagonal() * q.transpose();
    const SmallestEigen e = smallest_eigen(c);
    ASSERT_EQ(e.basis.cols(), 1) << "trial " << trial;
    EXPECT_NEAR(e.value, 0.1, 1e-12) << "trial " << trial;
    // The eigenvector's conditioning is ~ε / gap.
    EXPECT_NEAR(std::abs(e.basis.col(0).dot(q.col(n - 1))), 1.0, 1e-6) << "trial " << trial << " gap " << gap;
  }
}
