#include "ris/evolution/evolve.h"

#include <algorithm>
#include <chrono>
#include <fmt/format.h>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/batch_evaluators/thread_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <tbb/task_arena.h>

#include "ris/core/error.h"

namespace ris::evolution {

Optimizer parse_optimizer(const std::string& name) { return kOptimizers.parse(name, "optimizer"); }

std::string to_string(Optimizer o) { return kOptimizers.name(o); }

void EvolveParams::validate() const {
  ga.validate();
  if (!(cmaes_sigma0 > 0.0 && cmaes_sigma0 <= 1.0))
    throw InputError(fmt::format("evolve: cmaes_sigma0 = {} must be in (0, 1]", cmaes_sigma0));
  if (cmaes_max_generations < 1)
    throw InputError(fmt::format("evolve: cmaes_max_generations = {} must be >= 1", cmaes_max_generations));
  if (threads < 0) throw InputError(fmt::format("evolve: threads = {} must be 1, 0 (all cores) or more", threads));
}

namespace {

// Runs f with at most `threads` TBB workers (pagmo's thread_bfe runs on TBB) when threads > 1.
template <typename F>
void with_threads(int threads, F&& f) {
  if (threads > 1) {
    tbb::task_arena arena(threads);
    arena.execute(f);
  } else {
    f();
  }
}

Evolution run_ga(pagmo::population pop, const EvolveParams& params,
                 const std::function<void(const GenerationLog&)>& progress) {
  SteadyStateGAParams gp = params.ga;
  gp.seed = params.seed;
  if (params.max_evaluations > 0) {
    const auto n = static_cast<long long>(std::max<std::size_t>(1, pop.size()));
    const long long budget = static_cast<long long>(params.max_evaluations);
    gp.max_generations = static_cast<int>(std::min<long long>(gp.max_generations, std::max(1LL, (budget - n) / n)));
  }
  SteadyStateGA ga(gp);
  if (params.threads != 1) ga.set_bfe(pagmo::bfe{pagmo::thread_bfe{}});
  ga.set_progress(progress);
  with_threads(params.threads, [&] { pop = ga.evolve(pop); });
  return {std::move(pop), ga.get_log()};
}

// One CMA-ES generation at a time (its memory kept), under the GA's stop rule.
Evolution run_cmaes(pagmo::population pop, const EvolveParams& params,
                    const std::function<void(const GenerationLog&)>& progress) {
  pagmo::cmaes cm(1, -1, -1, -1, -1, params.cmaes_sigma0, 1e-300, 1e-300, true, true,
                  static_cast<unsigned>(params.seed));
  Evolution out;
  double reference = pop.champion_f()[0];
  int stall = 0;
  const unsigned long long initial = pop.get_problem().get_fevals();
  const auto t0 = std::chrono::steady_clock::now();
  for (int g = 1; g <= params.cmaes_max_generations; ++g) {
    if (params.max_evaluations > 0 && pop.get_problem().get_fevals() >= params.max_evaluations) break;
    pop = cm.evolve(pop);
    const double now = pop.champion_f()[0];
    if (now < reference - params.ga.min_improvement) {
      reference = now;
      stall = 0;
    } else {
      ++stall;
    }
    out.log.push_back({g, pop.get_problem().get_fevals() - initial, now, stall,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
    if (progress) progress(out.log.back());
    if (stall >= params.ga.stall_generations) break;
    if (params.ga.target_fitness && now <= *params.ga.target_fitness) break;
  }
  out.population = std::move(pop);
  return out;
}

}  // namespace

Evolution evolve(pagmo::population start, const EvolveParams& params,
                 const std::function<void(const GenerationLog&)>& progress) {
  params.validate();
  if (start.size() == 0) throw InputError("evolve: the start population is empty");
  return params.optimizer == Optimizer::thesis_ga ? run_ga(std::move(start), params, progress)
                                                  : run_cmaes(std::move(start), params, progress);
}

}  // namespace ris::evolution
