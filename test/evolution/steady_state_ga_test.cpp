#include "ris/evolution/steady_state_ga.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <pagmo/algorithm.hpp>
#include <pagmo/batch_evaluators/thread_bfe.hpp>
#include <pagmo/island.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/problems/rosenbrock.hpp>

#include "ris/core/error.h"
#include "problems.h"
#include "support/test_util.h"

namespace ris::evolution {
namespace {

pagmo::population run(const SteadyStateGA& ga, const pagmo::problem& p, unsigned pop_size = 30, unsigned seed = 7) {
  return ga.evolve(pagmo::population{p, pop_size, seed});
}

TEST(SteadyStateGA, MinimizesTheSphere) {
  SteadyStateGAParams params;  // thesis values: tournament 3, mutation 0.7, stall 50
  params.min_improvement = 1e-12;
  SteadyStateGA ga(params);
  const pagmo::population out = run(ga, pagmo::problem{Sphere{}});
  EXPECT_LT(out.champion_f()[0], 1e-3);
  for (double v : out.champion_x()) EXPECT_LT(std::abs(v), 0.05);
  // The best is never lost (the worst of a tournament is replaced, never a winner) and the run ends by stalling.
  const auto& log = ga.get_log();
  ASSERT_FALSE(log.empty());
  for (std::size_t i = 1; i < log.size(); ++i) EXPECT_LE(log[i].best_fitness, log[i - 1].best_fitness);
  EXPECT_EQ(log.back().stall, params.stall_generations);
  EXPECT_EQ(log.back().evaluations, static_cast<unsigned long long>(30 * log.size()));
}

TEST(SteadyStateGA, RunsAsAPagmoAlgorithm) {
  // Wrapped in pagmo::algorithm, as any pagmo user would: the UDA requirements hold.
  SteadyStateGAParams params;
  params.seed = 5;
  pagmo::algorithm algo{SteadyStateGA(params)};
  EXPECT_EQ(algo.get_name(), "Steady-state GA (thesis 5.1.3)");
  EXPECT_NE(algo.get_extra_info().find("\"tournament\":3"), std::string::npos);
  const pagmo::population out = algo.evolve(pagmo::population{pagmo::problem{Sphere{3}}, 20u, 1u});
  EXPECT_LT(out.champion_f()[0], 1e-2);
  // The same through a pagmo island.
  pagmo::island isl{algo, pagmo::population{pagmo::problem{Sphere{3}}, 20u, 1u}};
  isl.evolve();
  isl.wait_check();
  EXPECT_EQ(isl.get_population().champion_f(), out.champion_f());
}

TEST(SteadyStateGA, ApproachesTheRosenbrockMinimum) {
  SteadyStateGAParams params;
  params.stall_generations = 200;
  params.mutation_sigma = 0.05;
  SteadyStateGA ga(params);
  const pagmo::population out = run(ga, pagmo::problem{pagmo::rosenbrock{2}}, 40);
  EXPECT_LT(out.champion_f()[0], 1e-2);
  EXPECT_NEAR(out.champion_x()[0], 1.0, 0.15);
  EXPECT_NEAR(out.champion_x()[1], 1.0, 0.3);
}

TEST(SteadyStateGA, SameSeedSameRunAlsoWithThreads) {
  SteadyStateGAParams params;
  params.seed = 42;
  params.max_generations = 60;
  SteadyStateGA serial(params), threaded(params);
  threaded.set_bfe(pagmo::bfe{pagmo::thread_bfe{}});
  const pagmo::problem p{Sphere{8}};
  const auto a = run(serial, p), b = run(serial, p), c = run(threaded, p);
  EXPECT_EQ(a.get_x(), b.get_x());
  EXPECT_EQ(a.get_x(), c.get_x());
  EXPECT_EQ(a.champion_f(), c.champion_f());
  params.seed = 43;
  const auto d = run(SteadyStateGA(params), p);
  EXPECT_NE(a.get_x(), d.get_x());
}

TEST(SteadyStateGA, ProgressIsReportedEveryGenerationAndTargetsStopEarly) {
  SteadyStateGAParams params;
  params.target_fitness = 0.5;
  SteadyStateGA ga(params);
  int calls = 0;
  ga.set_progress([&](const GenerationLog& g) { EXPECT_EQ(g.generation, ++calls); });
  const auto out = run(ga, pagmo::problem{Sphere{}});
  EXPECT_EQ(calls, static_cast<int>(ga.get_log().size()));
  EXPECT_LE(out.champion_f()[0], 0.5);
  EXPECT_LT(ga.get_log().back().stall, params.stall_generations);
}

TEST(SteadyStateGA, RejectsWhatItCannotSolve) {
  using test::with;
  SteadyStateGA ga;
  EXPECT_THROW(run(ga, pagmo::problem{Sphere{}}, 2), std::invalid_argument);  // fewer than the tournament
  RIS_EXPECT_THROW_MSG(with<SteadyStateGAParams>([](auto& p) { p.tournament = 2; }).validate(), InputError,
                       "tournament = 2");
  RIS_EXPECT_THROW_MSG(SteadyStateGA{with<SteadyStateGAParams>([](auto& p) { p.mutation_probability = 1.5; })},
                       InputError, "mutation_probability = 1.5");
  RIS_EXPECT_THROW_MSG(with<SteadyStateGAParams>([](auto& p) { p.stall_generations = 0; }).validate(), InputError,
                       "stall_generations = 0");
}

TEST(SteadyStateGAParams, JsonRoundTripsAndNamesBadFields) {
  const auto q = test::expect_json_round_trip<SteadyStateGAParams>(
      {{"tournament", 5}, {"crossover", "uniform"}, {"target_fitness", 0.25}, {"seed", 99},
       {"mutation_probability", 0.25}, {"blend_alpha", 0.3}, {"stall_generations", 12}});
  EXPECT_EQ(q.crossover, Crossover::uniform);
  EXPECT_EQ(q.target_fitness, 0.25);
  EXPECT_FALSE(SteadyStateGAParams::from_json({{"target_fitness", nullptr}}).target_fitness);
  RIS_EXPECT_THROW_MSG(SteadyStateGAParams::from_json({{"blend_alpha", "wide"}}), InputError,
                       "ga.blend_alpha: expected a number, got 'wide'");
  RIS_EXPECT_THROW_MSG(SteadyStateGAParams::from_json({{"crossover", "one-point"}}), InputError,
                       "ga.crossover: expected blend or uniform, got 'one-point'");
  RIS_EXPECT_THROW_MSG(SteadyStateGAParams::from_json({{"tournamnet", 3}}), InputError, "ga.tournamnet",
                       "unknown field 'tournamnet'");
  RIS_EXPECT_THROW_MSG(SteadyStateGAParams::from_json({{"crossover", "one-point"}}), InputError, "one-point");
  RIS_EXPECT_THROW_MSG(SteadyStateGAParams::from_json({{"seed", "x"}}), InputError, "seed");
}

}  // namespace
}  // namespace ris::evolution
