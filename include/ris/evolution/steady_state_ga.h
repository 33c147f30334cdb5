// The thesis' steady-state genetic algorithm (5.1.3, after [108]), as a pagmo user-defined algorithm (UDA).
//
// One generation runs population-size tournaments. Each tournament draws `tournament` distinct random
// individuals; the two fittest are crossed, the child may be mutated, and it replaces the tournament's worst
// individual (steady state: a few individuals are replaced at a time, not the whole population). Tournaments
// are processed in batches of disjoint ones, so that the children of a batch can be evaluated in parallel (a
// pagmo::bfe, e.g. thread_bfe) while every random draw stays on the calling thread: a seed gives the same run
// whatever the number of threads. The run stops after `stall_generations` generations without improvement of
// the best fitness, at `max_generations`, or when the best fitness reaches `target_fitness`.
//
// Problems: single-objective, unconstrained, continuous (pagmo::problem with bounds). Genes are clipped to the
// bounds.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>

#include "ris/core/config.h"

namespace ris::evolution {

enum class Crossover {
  blend,    ///< BLX-α: each child gene uniform in [min − α d, max + α d] of the parents' genes (d = |difference|).
  uniform,  ///< Each child gene from either parent with probability 1/2.
};
inline constexpr auto kCrossovers =
    config::enum_table<Crossover>({{"blend", Crossover::blend}, {"uniform", Crossover::uniform}});

struct SteadyStateGAParams {
  int tournament = 3;                  ///< Individuals per tournament (thesis: 3) [individuals], >= 3.
  double mutation_probability = 0.7;   ///< Probability that a child is mutated (thesis: 0.7), in [0, 1].
  double mutation_sigma = 0.1;         ///< Mutation: Gaussian step on one random gene, std = this × (ub − lb).
  Crossover crossover = Crossover::blend;
  double blend_alpha = 0.5;            ///< α of BLX-α, >= 0.
  int stall_generations = 50;          ///< Stop after this many generations without improvement (thesis: 50).
  int max_generations = 10000;         ///< Hard cap [generations], >= 1.
  double min_improvement = 0.0;        ///< An improvement smaller than this does not reset the stall count.
  std::optional<double> target_fitness;  ///< Stop as soon as the best fitness is <= this.
  std::uint64_t seed = 1;              ///< Seed of every random draw of a run.

  /// Throws InputError naming the bad field and its value.
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("tournament", tournament)("mutation_probability", mutation_probability)("mutation_sigma", mutation_sigma)(
        "crossover", crossover, kCrossovers)("blend_alpha", blend_alpha)("stall_generations", stall_generations)(
        "max_generations", max_generations)("min_improvement", min_improvement)("target_fitness", target_fitness)(
        "seed", seed);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  /// Reads the fields present (others keep their defaults); throws InputError on unknown or bad fields.
  static SteadyStateGAParams from_json(const nlohmann::json& j, const std::string& path = "ga") {
    return config::from_json<SteadyStateGAParams>(j, path);
  }
};

/// One line of the run's log, per generation.
struct GenerationLog {
  int generation = 0;                   ///< From 1.
  unsigned long long evaluations = 0;   ///< Fitness evaluations so far, initial population excluded.
  double best_fitness = 0.0;
  int stall = 0;                        ///< Generations since the last improvement.
  double seconds = 0.0;                 ///< Wall time since the start of the run [s].
};

/// Where a search's log first reaches `threshold` (best fitness at or below it): evaluations and seconds then
/// (the last entry's when it never does; zeros for an empty log).
std::pair<unsigned long long, double> first_reaching(const std::vector<GenerationLog>& log, double threshold);

class SteadyStateGA {
 public:
  explicit SteadyStateGA(SteadyStateGAParams params = {});

  /// pagmo's UDA interface: evolves `pop` (at least `tournament` individuals) and returns it. Throws
  /// std::invalid_argument (pagmo's convention) for a multi-objective, constrained or integer problem, or a
  /// population too small.
  pagmo::population evolve(pagmo::population pop) const;

  /// Evaluate children with this batch evaluator (e.g. pagmo::bfe{pagmo::thread_bfe{}}); without it they are
  /// evaluated one by one on the calling thread.
  void set_bfe(const pagmo::bfe& b) { bfe_ = b; }
  /// Called after every generation (progress display); may be empty.
  void set_progress(std::function<void(const GenerationLog&)> f) { progress_ = std::move(f); }
  void set_seed(unsigned seed) { params_.seed = seed; }
  unsigned get_seed() const { return static_cast<unsigned>(params_.seed); }

  std::string get_name() const { return "Steady-state GA (thesis 5.1.3)"; }
  std::string get_extra_info() const;
  const SteadyStateGAParams& params() const { return params_; }
  /// The log of the last evolve() (pagmo's get_log() convention).
  const std::vector<GenerationLog>& get_log() const { return log_; }

 private:
  SteadyStateGAParams params_;
  std::optional<pagmo::bfe> bfe_;
  std::function<void(const GenerationLog&)> progress_;
  mutable std::vector<GenerationLog> log_;
};

}  // namespace ris::evolution
