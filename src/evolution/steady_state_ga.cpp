#include "ris/evolution/steady_state_ga.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <numeric>
#include <random>
#include <stdexcept>

#include "ris/core/error.h"

namespace ris::evolution {

void SteadyStateGAParams::validate() const {
  if (tournament < 3) throw InputError(fmt::format("steady-state GA: tournament = {} must be at least 3", tournament));
  if (!(mutation_probability >= 0.0 && mutation_probability <= 1.0))
    throw InputError(fmt::format("steady-state GA: mutation_probability = {} must be in [0, 1]", mutation_probability));
  if (!(mutation_sigma > 0.0 && std::isfinite(mutation_sigma)))
    throw InputError(fmt::format("steady-state GA: mutation_sigma = {} must be positive", mutation_sigma));
  if (!(blend_alpha >= 0.0 && std::isfinite(blend_alpha)))
    throw InputError(fmt::format("steady-state GA: blend_alpha = {} must be >= 0", blend_alpha));
  if (stall_generations < 1)
    throw InputError(fmt::format("steady-state GA: stall_generations = {} must be at least 1", stall_generations));
  if (max_generations < 1)
    throw InputError(fmt::format("steady-state GA: max_generations = {} must be at least 1", max_generations));
  if (!(min_improvement >= 0.0 && std::isfinite(min_improvement)))
    throw InputError(fmt::format("steady-state GA: min_improvement = {} must be >= 0", min_improvement));
  if (target_fitness && !std::isfinite(*target_fitness))
    throw InputError(fmt::format("steady-state GA: target_fitness = {} must be finite", *target_fitness));
}

SteadyStateGA::SteadyStateGA(SteadyStateGAParams params) : params_(std::move(params)) { params_.validate(); }

std::string SteadyStateGA::get_extra_info() const { return params_.to_json().dump(); }

pagmo::population SteadyStateGA::evolve(pagmo::population pop) const {
  log_.clear();
  auto& prob = pop.get_problem();
  if (prob.get_nobj() != 1 || prob.get_nc() != 0 || prob.get_nix() != 0)
    throw std::invalid_argument("steady-state GA: needs a single-objective, unconstrained, continuous problem, got " +
                                prob.get_name());
  const std::size_t n = pop.size(), k = static_cast<std::size_t>(params_.tournament);
  if (n < k)
    throw std::invalid_argument(fmt::format("steady-state GA: the population has {} individuals, fewer than the "
                                            "tournament of {}", n, k));
  const auto [lb, ub] = prob.get_bounds();
  const std::size_t dim = lb.size();
  std::mt19937_64 rng(params_.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);

  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  const std::size_t batch = n / k;  // disjoint tournaments per batch
  std::vector<std::vector<double>> children;
  std::vector<std::size_t> replaced;
  pagmo::vector_double dvs;

  const auto start = std::chrono::steady_clock::now();
  double best = pop.get_f()[pop.best_idx()][0], reference = best;
  unsigned long long evaluations = 0;
  int stall = 0;
  for (int gen = 1; gen <= params_.max_generations; ++gen) {
    for (std::size_t done = 0; done < n;) {
      const std::size_t count = std::min(batch, n - done);
      std::shuffle(order.begin(), order.end(), rng);
      children.clear();
      replaced.clear();
      const auto& fs = pop.get_f();
      const auto& xs = pop.get_x();
      for (std::size_t t = 0; t < count; ++t) {
        // Tournament t: order[t*k .. t*k+k); the two fittest are crossed, the worst is replaced.
        std::vector<std::size_t> members(order.begin() + static_cast<std::ptrdiff_t>(t * k),
                                         order.begin() + static_cast<std::ptrdiff_t>(t * k + k));
        std::sort(members.begin(), members.end(), [&](std::size_t a, std::size_t b) {
          return fs[a][0] < fs[b][0] || (fs[a][0] == fs[b][0] && a < b);
        });
        const auto& p1 = xs[members[0]];
        const auto& p2 = xs[members[1]];
        std::vector<double> child(dim);
        for (std::size_t g = 0; g < dim; ++g) {
          if (params_.crossover == Crossover::uniform) {
            child[g] = unit(rng) < 0.5 ? p1[g] : p2[g];
          } else {
            const double lo = std::min(p1[g], p2[g]), hi = std::max(p1[g], p2[g]), d = hi - lo;
            child[g] = lo - params_.blend_alpha * d + unit(rng) * (1.0 + 2.0 * params_.blend_alpha) * d;
          }
        }
        if (unit(rng) < params_.mutation_probability) {
          const std::size_t g = static_cast<std::size_t>(unit(rng) * static_cast<double>(dim)) % dim;
          child[g] += params_.mutation_sigma * (ub[g] - lb[g]) * gauss(rng);
        }
        for (std::size_t g = 0; g < dim; ++g) child[g] = std::clamp(child[g], lb[g], ub[g]);
        children.push_back(std::move(child));
        replaced.push_back(members.back());
      }
      // Evaluate the batch (in parallel with a bfe), then replace.
      std::vector<double> fitness(count);
      if (bfe_) {
        dvs.clear();
        for (const auto& c : children) dvs.insert(dvs.end(), c.begin(), c.end());
        const pagmo::vector_double f = (*bfe_)(prob, dvs);
        std::copy(f.begin(), f.end(), fitness.begin());
      } else {
        for (std::size_t t = 0; t < count; ++t) fitness[t] = prob.fitness(children[t])[0];
      }
      evaluations += count;
      for (std::size_t t = 0; t < count; ++t) pop.set_xf(replaced[t], children[t], {fitness[t]});
      done += count;
    }
    // Stall counts generations since the best last improved on `reference` (the best at the last reset) by more
    // than min_improvement, so slow steady progress below the threshold still ends the run.
    best = std::min(best, pop.get_f()[pop.best_idx()][0]);
    if (best < reference - params_.min_improvement) {
      reference = best;
      stall = 0;
    } else {
      ++stall;
    }
    log_.push_back({gen, evaluations, best, stall,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
    if (progress_) progress_(log_.back());
    if (stall >= params_.stall_generations) break;
    if (params_.target_fitness && best <= *params_.target_fitness) break;
  }
  return pop;
}

std::pair<unsigned long long, double> first_reaching(const std::vector<GenerationLog>& log, double threshold) {
  for (const auto& g : log)
    if (g.best_fitness <= threshold) return {g.evaluations, g.seconds};
  return log.empty() ? std::pair<unsigned long long, double>{0, 0.0} : std::pair{log.back().evaluations, log.back().seconds};
}

}  // namespace ris::evolution
