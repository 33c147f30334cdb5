// One evolutionary search, shared by Object Reconstruction (a mental image) and the Execution Core (a joint
// trajectory): the thesis' steady-state GA or pagmo's CMA-ES on a pagmo problem, from a population the caller
// draws, under one stop rule.
//
// The stop rule (both optimizers): a generation improves the search when its best fitness is below the
// reference by more than `ga.min_improvement`; the reference then becomes that fitness and the stall count goes
// back to 0, otherwise the count grows by one (an improvement smaller than min_improvement never moves the
// reference, so many small ones add up to a reset). The search stops after `ga.stall_generations` generations
// without improvement, when the best fitness reaches `ga.target_fitness`, at the generation cap (the GA's
// `ga.max_generations`, CMA-ES' `cmaes_max_generations`) or when the problem has been evaluated
// `max_evaluations` times.
//
// Threads: the GA evaluates its children on `threads` threads (1: the calling thread; 0: all cores; n > 1: at
// most n), with every random draw on the calling thread, so a seed gives the same search on any number of them.
// pagmo 2.18's CMA-ES has no batch evaluator: it runs on the calling thread.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <pagmo/population.hpp>

#include "ris/core/config.h"
#include "ris/evolution/steady_state_ga.h"

namespace ris::evolution {

enum class Optimizer {
  thesis_ga,  ///< SteadyStateGA, the thesis' algorithm.
  cmaes,      ///< pagmo's CMA-ES on the same problem.
};
inline constexpr auto kOptimizers =
    config::enum_table<Optimizer>({{"ga", Optimizer::thesis_ga}, {"cmaes", Optimizer::cmaes}});
/// "ga" or "cmaes"; throws InputError otherwise.
Optimizer parse_optimizer(const std::string& name);
std::string to_string(Optimizer o);

struct EvolveParams {
  Optimizer optimizer = Optimizer::thesis_ga;
  SteadyStateGAParams ga;                 ///< The GA's operators and the stop rule of both optimizers.
  double cmaes_sigma0 = 0.3;              ///< CMA-ES: initial step, relative to the bounds, in (0, 1].
  int cmaes_max_generations = 400;        ///< CMA-ES: at most this many generations, >= 1.
  unsigned long long max_evaluations = 0; ///< Stop once the problem counts this many evaluations (the start
                                          ///< population's included); 0: no budget. The GA's generations are
                                          ///< then capped at (max_evaluations − population) / population.
  int threads = 1;                        ///< GA evaluation threads: 1, 0 (all cores) or n > 1 (at most n).
  std::uint64_t seed = 1;                 ///< Seeds the optimizer (ga.seed is overridden by it).

  /// Throws InputError naming the bad field and its value.
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("optimizer", optimizer, kOptimizers)("ga", ga)("cmaes_sigma0", cmaes_sigma0)(
        "cmaes_max_generations", cmaes_max_generations)("max_evaluations", max_evaluations)("threads", threads)(
        "seed", seed);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static EvolveParams from_json(const nlohmann::json& j, const std::string& path = "evolve") {
    return config::from_json<EvolveParams>(j, path);
  }
};

/// The evolved population (its champion is the result; its problem counts the evaluations) and the log, one
/// entry per generation.
struct Evolution {
  pagmo::population population;
  std::vector<GenerationLog> log;
};

/// Evolves `start` (the caller's initial population: random, or around a seed) under `params`. Throws InputError
/// for bad parameters or a population smaller than the GA's tournament.
Evolution evolve(pagmo::population start, const EvolveParams& params,
                 const std::function<void(const GenerationLog&)>& progress = {});

}  // namespace ris::evolution
