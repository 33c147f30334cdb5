// The Execution Core's costs: DTW cells per second (the one-row recurrence against the full-matrix reference),
// rollouts per second of the waxing experiment's genome with the ground-truth sensor (as evolved: no contact
// dynamics; and with them) and with the camera sensor, and a whole 3000-rollout evolution on every core.
//
// Run: build/bench/bench_execution --benchmark_format=json (items_per_second: cells/s, rollouts/s)
#include <benchmark/benchmark.h>

#include <random>

#include "ratio_main.h"
#include "reference/reference.h"
#include "ris/execution/demonstrations.h"
#include "ris/execution/dtw.h"
#include "ris/execution/execution.h"

namespace {

namespace ex = ris::execution;

std::vector<double> random_sequence(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> v(n);
  for (auto& x : v) x = u(rng);
  return v;
}

void BM_Dtw(benchmark::State& state) {
  const auto n = std::size_t(state.range(0));
  const auto x = random_sequence(n, 1), y = random_sequence(n, 2);
  for (auto _ : state) benchmark::DoNotOptimize(ex::dtw(x.data(), n, y.data(), n));
  state.SetItemsProcessed(std::int64_t(state.iterations() * n * n));
}
BENCHMARK(BM_Dtw)->Arg(50)->Name("BM_Dtw50/optimized");
BENCHMARK(BM_Dtw)->Arg(500)->Name("BM_Dtw500/optimized");

void BM_DtwNaive(benchmark::State& state) {
  const auto n = std::size_t(state.range(0));
  const auto x = random_sequence(n, 1), y = random_sequence(n, 2);
  for (auto _ : state) benchmark::DoNotOptimize(ex::dtw_reference(x.data(), n, y.data(), n));
  state.SetItemsProcessed(std::int64_t(state.iterations() * n * n));
}
BENCHMARK(BM_DtwNaive)->Arg(50)->Name("BM_Dtw50/naive");
BENCHMARK(BM_DtwNaive)->Arg(500)->Name("BM_Dtw500/naive");

// The waxing experiment's action (10 s) and its IK-seeded genome, shared by the rollout benchmarks.
struct Waxing {
  ex::Generalization action = ex::generalize(ex::demonstrate("wax", 10, ex::DemoParams{}));  // as the experiment
  ex::ExecuteResult seeded = [this] {
    ex::ExecuteParams p;
    p.population = 20;
    p.max_evaluations = 2 * p.population + 1;  // the fewest execute_action takes: one generation past the first
    p.threads = 1;
    return ex::execute_action(action, ex::demonstration_box(), p);
  }();
};
const Waxing& waxing() {
  static const Waxing w;
  return w;
}

void rollouts(benchmark::State& state, ex::Sensor sensor, bool contacts = false) {
  const Waxing& w = waxing();
  ex::RolloutParams p;
  p.sensor = sensor;
  p.contacts = contacts;
  const ex::Rollout rollout(ex::demonstration_box(), p, w.action.mean_duration_s(), w.seeded.waypoints.front());
  for (auto _ : state) benchmark::DoNotOptimize(rollout.run(w.seeded.genome));
  state.SetItemsProcessed(state.iterations());
}
void BM_RolloutGroundTruth(benchmark::State& state) { rollouts(state, ex::Sensor::ground_truth); }
void BM_RolloutCamera(benchmark::State& state) { rollouts(state, ex::Sensor::camera); }
void BM_RolloutGroundTruthWithContacts(benchmark::State& state) { rollouts(state, ex::Sensor::ground_truth, true); }
BENCHMARK(BM_RolloutGroundTruth)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RolloutGroundTruthWithContacts)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RolloutCamera)->Unit(benchmark::kMillisecond)->UseRealTime();

// 3000 rollouts of the thesis' GA from random genomes, rollouts in parallel on every core (wall time).
void BM_Evolve3000Rollouts(benchmark::State& state) {
  const Waxing& w = waxing();
  for (auto _ : state) {
    ex::ExecuteParams p;
    p.optimizer = ris::evolution::Optimizer::thesis_ga;
    p.seed_with_ik = false;
    p.search_radius_rad = 0;
    p.max_evaluations = 3000;
    p.ga.stall_generations = 100000;  // spend the whole budget
    p.threads = 0;
    benchmark::DoNotOptimize(ex::execute_action(w.action, ex::demonstration_box(), p).discrepancy);
  }
}
BENCHMARK(BM_Evolve3000Rollouts)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

int main(int argc, char** argv) { return ris::bench::ratio_main(argc, argv); }
