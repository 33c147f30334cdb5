#include "ris/inference/affine.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

using namespace ris::inference;

namespace {

// Reference projection onto {x : A x = b} for full-row-rank A: c − Aᵀ(AAᵀ)⁻¹(Ac − b).
Eigen::VectorXd reference_projection(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& c) {
  return c - a.transpose() * (a * a.transpose()).ldlt().solve(a * c - b);
}

}  // namespace

TEST(Affine, TwoLinesIn2DMeetAtAPoint) {
  Eigen::MatrixXd a(2, 2);
  a << 1, 0, 0, 1;
  const AffineSubspace m(a, Eigen::Vector2d(1, 2));
  EXPECT_EQ(m.dimension(), 0);
  EXPECT_TRUE(m.project(Eigen::Vector2d(-5, 7)).isApprox(Eigen::Vector2d(1, 2)));
  EXPECT_FALSE(m.least_squares());
}

TEST(Affine, TwoPlanesIn3DMeetInALine) {
  Eigen::MatrixXd a(2, 3);
  a << 1, 0, 0, 0, 1, 0;
  const AffineSubspace m(a, Eigen::Vector2d(1, 2));
  EXPECT_EQ(m.dimension(), 1);
  EXPECT_TRUE(m.project(Eigen::Vector3d(0, 0, 5)).isApprox(Eigen::Vector3d(1, 2, 5)));
}

TEST(Affine, ObliquePlanesHandComputed) {
  // x + y = 2 and x − y = 0 in 2D meet at (1, 1); the normals are not orthogonal after normalization.
  Eigen::MatrixXd a(2, 2);
  const double s = 1.0 / std::sqrt(2.0);
  a << s, s, s, -s;
  const AffineSubspace m(a, Eigen::Vector2d(2 * s, 0));
  EXPECT_TRUE(m.project(Eigen::Vector2d(3, -4)).isApprox(Eigen::Vector2d(1, 1), 1e-12));
  // 3D: the plane x + y + z = 3 and z = 0 meet in the line x + y = 3, z = 0. Projecting (3, 3, 3).
  Eigen::MatrixXd b(2, 3);
  const double t = 1.0 / std::sqrt(3.0);
  b << t, t, t, 0, 0, 1;
  const AffineSubspace l(b, Eigen::Vector2d(3 * t, 0));
  EXPECT_TRUE(l.project(Eigen::Vector3d(3, 3, 3)).isApprox(Eigen::Vector3d(1.5, 1.5, 0), 1e-12));
}

namespace {
// Two planes x = b0 and x = b1 in the plane: parallel (b0 != b1) or the same plane twice (b0 == b1).
AffineSubspace twice_x(double b0, double b1) {
  Eigen::MatrixXd a(2, 2);
  a << 1, 0, 1, 0;
  return AffineSubspace(a, Eigen::Vector2d(b0, b1));
}
}  // namespace

TEST(Affine, ParallelPlanesAreSolvedInLeastSquares) {
  const AffineSubspace m = twice_x(0, 1);
  EXPECT_TRUE(m.least_squares());
  EXPECT_EQ(m.dimension(), 1);
  EXPECT_NEAR(m.inconsistency(), std::sqrt(0.5), 1e-12);
  EXPECT_TRUE(m.project(Eigen::Vector2d(3, 4)).isApprox(Eigen::Vector2d(0.5, 4)));
  ASSERT_EQ(m.dependent().size(), 1u);
  EXPECT_EQ(m.dependent()[0], 1);
}

TEST(Affine, RedundantPlaneIsNotLeastSquares) {
  const AffineSubspace m = twice_x(0.5, 0.5);
  EXPECT_FALSE(m.least_squares());
  EXPECT_EQ(m.dimension(), 1);
}

TEST(Affine, MorePlanesThanDimensionsMatchesNormalEquations) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 2 + trial % 4, q = n + 1 + trial % 3;
    Eigen::MatrixXd a = Eigen::MatrixXd::NullaryExpr(q, n, [&] { return g(rng); });
    a.rowwise().normalize();
    const Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(q, [&] { return g(rng); });
    const AffineSubspace m(a, b);
    ASSERT_TRUE(m.least_squares());
    EXPECT_EQ(m.dimension(), 0);
    const Eigen::VectorXd x_ref = (a.transpose() * a).ldlt().solve(a.transpose() * b);
    EXPECT_TRUE(m.project(Eigen::VectorXd::Zero(n)).isApprox(x_ref, 1e-9)) << "trial " << trial;
  }
}

TEST(Affine, SeededSweepProjectionLiesOnMAndMatchesReference) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 21;               // 2..22 dimensions
    const int q = 1 + static_cast<int>(rng() % static_cast<std::uint64_t>(n));  // 1..n planes
    Eigen::MatrixXd a = Eigen::MatrixXd::NullaryExpr(q, n, [&] { return g(rng); });
    a.rowwise().normalize();
    const Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(q, [&] { return g(rng); });
    const Eigen::VectorXd c = Eigen::VectorXd::NullaryExpr(n, [&] { return 3.0 * g(rng); });
    const AffineSubspace m(a, b);
    const Eigen::VectorXd x = m.project(c);
    ASSERT_TRUE(x.allFinite()) << "trial " << trial;
    EXPECT_LT((a * x - b).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial << " n=" << n << " q=" << q;
    EXPECT_LT((x - reference_projection(a, b, c)).norm(), 1e-8) << "trial " << trial;
    EXPECT_LT((m.project(x) - x).norm(), 1e-9) << "idempotent, trial " << trial;
    EXPECT_EQ(m.dimension(), n - q);
  }
}

TEST(Affine, WholeSpaceLeavesPointsUnchanged) {
  const AffineSubspace m(3);
  EXPECT_EQ(m.dimension(), 3);
  EXPECT_TRUE(m.project(Eigen::Vector3d(1, 2, 3)).isApprox(Eigen::Vector3d(1, 2, 3)));
}
