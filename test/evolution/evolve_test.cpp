#include "ris/evolution/evolve.h"

#include <gtest/gtest.h>

#include <pagmo/problem.hpp>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::evolution {
namespace {

// Sphere in `dim` dimensions on [-5, 5], minimum 0 at the origin.
struct Sphere {
  unsigned dim = 4;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    double s = 0.0;
    for (double v : x) s += v * v;
    return {s};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(dim, -5.0), pagmo::vector_double(dim, 5.0)};
  }
  pagmo::thread_safety get_thread_safety() const { return pagmo::thread_safety::constant; }
};

// The same value everywhere: no generation can improve.
struct Flat {
  pagmo::vector_double fitness(const pagmo::vector_double&) const { return {1.0}; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const { return {{-1.0, -1.0}, {1.0, 1.0}}; }
};

pagmo::population start(const pagmo::problem& p, unsigned n = 20, unsigned seed = 3) {
  return pagmo::population{p, n, seed};
}

EvolveParams params_for(Optimizer o) {
  EvolveParams p;
  p.optimizer = o;
  p.ga.stall_generations = 7;
  return p;
}

class EvolveBoth : public ::testing::TestWithParam<Optimizer> {};

TEST_P(EvolveBoth, StopsAfterStallGenerationsWithoutImprovement) {
  const EvolveParams p = params_for(GetParam());
  const Evolution e = evolve(start(pagmo::problem{Flat{}}), p);
  ASSERT_EQ(e.log.size(), 7u);
  for (std::size_t g = 0; g < e.log.size(); ++g) {
    EXPECT_EQ(e.log[g].generation, static_cast<int>(g + 1));
    EXPECT_EQ(e.log[g].stall, static_cast<int>(g + 1));
  }
}

// The one stall rule, read back from the log: the stall count goes back to 0 exactly when a generation's best is
// below the reference by more than min_improvement, and the reference only moves then.
TEST_P(EvolveBoth, TheStallCountFollowsTheReferenceRule) {
  EvolveParams p = params_for(GetParam());
  p.ga.min_improvement = 0.05;
  p.ga.stall_generations = 15;
  const pagmo::population pop = start(pagmo::problem{Sphere{}});
  double reference = pop.champion_f()[0];
  const Evolution e = evolve(pop, p);
  ASSERT_FALSE(e.log.empty());
  int expected_stall = 0, resets = 0, small_steps = 0;
  double previous = reference;
  for (const GenerationLog& g : e.log) {
    if (g.best_fitness < reference - p.ga.min_improvement) {
      reference = g.best_fitness;
      expected_stall = 0;
      ++resets;
    } else {
      ++expected_stall;
      if (g.best_fitness < previous) ++small_steps;  // improved, but by too little to count
    }
    previous = g.best_fitness;
    EXPECT_EQ(g.stall, expected_stall) << "generation " << g.generation;
  }
  EXPECT_GT(resets, 0);
  EXPECT_GT(small_steps, 0) << "the run should include improvements smaller than min_improvement";
  EXPECT_EQ(e.log.back().stall, p.ga.stall_generations);
}

TEST_P(EvolveBoth, TheEvaluationBudgetBoundsTheSearch) {
  EvolveParams p = params_for(GetParam());
  p.ga.stall_generations = 1000;
  p.max_evaluations = 300;
  const Evolution e = evolve(start(pagmo::problem{Sphere{}}), p);
  const unsigned long long used = e.population.get_problem().get_fevals();
  EXPECT_GE(used, 300u - 20u);
  EXPECT_LT(used, 300u + 20u);  // at most one generation past it
  if (GetParam() == Optimizer::thesis_ga) {
    EXPECT_EQ(e.log.size(), (300u - 20u) / 20u);
  }
}

TEST_P(EvolveBoth, ASeedGivesTheSameSearchOnAnyNumberOfThreads) {
  EvolveParams p = params_for(GetParam());
  p.seed = 11;
  const Evolution one = evolve(start(pagmo::problem{Sphere{}}), p);
  p.threads = 2;
  const Evolution two = evolve(start(pagmo::problem{Sphere{}}), p);
  p.threads = 0;
  const Evolution all = evolve(start(pagmo::problem{Sphere{}}), p);
  EXPECT_EQ(one.population.champion_x(), two.population.champion_x());
  EXPECT_EQ(one.population.champion_x(), all.population.champion_x());
  EXPECT_EQ(one.log.size(), two.log.size());
  EXPECT_LT(one.population.champion_f()[0], start(pagmo::problem{Sphere{}}).champion_f()[0]);
}

INSTANTIATE_TEST_SUITE_P(Optimizers, EvolveBoth, ::testing::Values(Optimizer::thesis_ga, Optimizer::cmaes),
                         [](const auto& info) { return to_string(info.param); });

TEST(Evolve, BadParametersAreNamed) {
  EvolveParams p;
  p.threads = -1;
  RIS_EXPECT_THROW_MSG(evolve(start(pagmo::problem{Sphere{}}), p), InputError, "threads = -1");
  p = {};
  p.cmaes_sigma0 = 0.0;
  RIS_EXPECT_THROW_MSG(evolve(start(pagmo::problem{Sphere{}}), p), InputError, "cmaes_sigma0 = 0");
  p = {};
  RIS_EXPECT_THROW_MSG(evolve(pagmo::population{pagmo::problem{Sphere{}}}, p), InputError, "start population is empty");
  RIS_EXPECT_THROW_MSG(parse_optimizer("adam"), InputError, "unknown optimizer 'adam'", "ga", "cmaes");
  EXPECT_EQ(parse_optimizer(to_string(Optimizer::cmaes)), Optimizer::cmaes);
}

}  // namespace
}  // namespace ris::evolution
