// Helpers shared by the ris tests: exception-message checks and seeded random clouds.
#pragma once

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <random>
#include <string>

#include "ris/grounding/semantic_point_cloud.h"

/// Expects `statement` to throw `exception_type` whose what() contains `substring`.
#define RIS_EXPECT_THROW_WITH(statement, exception_type, substring)                                   \
  do {                                                                                                \
    try {                                                                                             \
      statement;                                                                                      \
      ADD_FAILURE() << "expected " #exception_type " containing \"" << (substring) << "\"";           \
    } catch (const exception_type& e) {                                                               \
      EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr(substring));                            \
    }                                                                                                 \
  } while (0)

namespace ris::test {

/// A cloud of `words` words in `dim` identity-normalized dimensions: each push has `per_push` distinct
/// random words and features drawn around a per-word centre (spread `spread`), so that words differ.
inline grounding::SemanticPointCloud random_cloud(std::uint64_t seed, int words, int pushes, int dim, int per_push = 3,
                                                  double spread = 0.1) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, spread);
  std::vector<Eigen::VectorXd> centres;
  for (int w = 0; w < words; ++w) centres.push_back(Eigen::VectorXd::NullaryExpr(dim, [&] { return u(rng); }));
  grounding::SemanticPointCloud cloud(grounding::FeatureSchema::identity(static_cast<std::size_t>(dim)));
  std::uniform_int_distribution<int> pick(0, words - 1);
  for (int p = 0; p < pushes; ++p) {
    std::vector<int> ids;
    while (static_cast<int>(ids.size()) < per_push) {
      const int w = pick(rng);
      if (std::find(ids.begin(), ids.end(), w) == ids.end()) ids.push_back(w);
    }
    Eigen::VectorXd f = Eigen::VectorXd::Zero(dim);
    for (int w : ids) f += centres[static_cast<std::size_t>(w)];
    f /= per_push;
    for (int k = 0; k < dim; ++k) f[k] += g(rng);
    std::vector<std::string> names;
    for (int w : ids) names.push_back("w" + std::to_string(w));
    cloud.push(names, f, {"test", "2026-01-01T00:00:00.000Z", ""});
  }
  return cloud;
}

}  // namespace ris::test
