#include "ris/evolution/evolve.h"

#include <gtest/gtest.h>

#include <pagmo/problem.hpp>

#include "ris/core/error.h"
#include "problems.h"
#include "support/test_util.h"

namespace ris::evolution {
namespace {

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
  const pagmo::population pop = start(pagmo::problem{Sphere{4}});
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
  const Evolution e = evolve(start(pagmo::problem{Sphere{4}}), p);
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
  const Evolution one = evolve(start(pagmo::problem{Sphere{4}}), p);
  p.threads = 2;
  const Evolution two = evolve(start(pagmo::problem{Sphere{4}}), p);
  p.threads = 0;
  const Evolution all = evolve(start(pagmo::problem{Sphere{4}}), p);
  EXPECT_EQ(one.population.champion_x(), two.population.champion_x());
  EXPECT_EQ(one.population.champion_x(), all.population.champion_x());
  EXPECT_EQ(one.log.size(), two.log.size());
  EXPECT_LT(one.population.champion_f()[0], start(pagmo::problem{Sphere{4}}).champion_f()[0]);
}

INSTANTIATE_TEST_SUITE_P(Optimizers, EvolveBoth, ::testing::Values(Optimizer::thesis_ga, Optimizer::cmaes),
                         [](const auto& param_info) { return to_string(param_info.param); });

TEST(Evolve, BadParametersAreNamed) {
  EvolveParams p;
  p.threads = -1;
  RIS_EXPECT_THROW_MSG(evolve(start(pagmo::problem{Sphere{4}}), p), InputError, "threads = -1");
  p = {};
  p.cmaes_sigma0 = 0.0;
  RIS_EXPECT_THROW_MSG(evolve(start(pagmo::problem{Sphere{4}}), p), InputError, "cmaes_sigma0 = 0");
  p = {};
  RIS_EXPECT_THROW_MSG(evolve(pagmo::population{pagmo::problem{Sphere{4}}}, p), InputError, "start population is empty");
  RIS_EXPECT_THROW_MSG(parse_optimizer("adam"), InputError, "optimizer: expected ga or cmaes, got 'adam'");
  EXPECT_EQ(parse_optimizer(to_string(Optimizer::cmaes)), Optimizer::cmaes);
}

TEST(EvolveParams, JsonRoundTripsAndNamesBadFields) {
  const auto q = test::expect_json_round_trip<EvolveParams>(
      {{"optimizer", "cmaes"}, {"ga", {{"tournament", 4}, {"crossover", "uniform"}, {"target_fitness", 0.5}}},
       {"cmaes_sigma0", 0.05}, {"cmaes_max_generations", 77}, {"max_evaluations", 12345}, {"threads", 0},
       {"seed", 42}});
  EXPECT_EQ(q.optimizer, Optimizer::cmaes);
  EXPECT_EQ(q.ga.tournament, 4);
  EXPECT_EQ(q.ga.crossover, Crossover::uniform);
  EXPECT_EQ(q.ga.target_fitness, 0.5);
  RIS_EXPECT_THROW_MSG(EvolveParams::from_json({{"threads", "two"}}), InputError,
                       "evolve.threads: expected an integer in [", "got 'two'");
  RIS_EXPECT_THROW_MSG(EvolveParams::from_json({{"ga", {{"tournamnet", 3}}}}), InputError, "evolve.ga.tournamnet",
                       "unknown field 'tournamnet'");
  RIS_EXPECT_THROW_MSG(EvolveParams::from_json({{"optimizer", "adam"}}), InputError,
                       "evolve.optimizer: expected ga or cmaes, got 'adam'");
  RIS_EXPECT_THROW_MSG(EvolveParams::from_json({{"cmaes_sigma0", 2.0}}), InputError, "cmaes_sigma0 = 2");
}

}  // namespace
}  // namespace ris::evolution
