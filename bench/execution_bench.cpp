// The Execution Core's costs: DTW cells per second (the wavefront against the full-matrix reference, with and without
// a band, per instruction set, and in the joint mode), rollouts per second of the waxing experiment's genome with the
// ground-truth sensor (as evolved: no contact dynamics; and with them) and with the camera sensor, and a whole
// 3000-rollout evolution on every core.
//
// Run: build/bench/bench_execution --benchmark_format=json (items_per_second: cells/s, rollouts/s; the DTW
// benchmarks also count cells/s as "cells")
#include <benchmark/benchmark.h>

#include <optional>
#include <random>
#include <string>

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

// DTW of two random sequences of n samples each, the band `window` (1: none), reported as cells per second
// (n², band or not: a band's speed shows as more cells per second). `isa` forces an instruction set; without it
// dtw takes the widest the processor has. "naive" is the full-matrix reference the tests compare dtw with.
void dtw_cells(benchmark::State& state, std::size_t n, double window, bool naive,
               std::optional<ex::detail::DtwIsa> isa = std::nullopt) {
  if (isa && !ex::detail::dtw_isa_supported(*isa)) {
    state.SkipWithError((std::string("this processor lacks ") + ex::detail::dtw_isa_name(*isa)).c_str());
    return;
  }
  ex::detail::dtw_force_isa(isa);
  const auto x = random_sequence(n, 1), y = random_sequence(n, 2);
  for (auto _ : state)
    benchmark::DoNotOptimize(naive ? ex::dtw_reference(x.data(), n, y.data(), n, window)
                                   : ex::dtw(x.data(), n, y.data(), n, window));
  ex::detail::dtw_force_isa(std::nullopt);
  const double cells = double(state.iterations()) * double(n) * double(n);
  state.SetItemsProcessed(std::int64_t(cells));
  state.counters["cells"] = benchmark::Counter(cells, benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(dtw_cells, 50, 50, 1.0, false)->Name("BM_Dtw50/optimized");
BENCHMARK_CAPTURE(dtw_cells, 50, 50, 1.0, true)->Name("BM_Dtw50/naive");
BENCHMARK_CAPTURE(dtw_cells, 100, 100, 1.0, false)->Name("BM_Dtw100/optimized");
BENCHMARK_CAPTURE(dtw_cells, 100, 100, 1.0, true)->Name("BM_Dtw100/naive");
BENCHMARK_CAPTURE(dtw_cells, 500, 500, 1.0, false)->Name("BM_Dtw500/optimized");
BENCHMARK_CAPTURE(dtw_cells, 500, 500, 1.0, true)->Name("BM_Dtw500/naive");
BENCHMARK_CAPTURE(dtw_cells, 500band, 500, 0.1, false)->Name("BM_Dtw500Band0.1/optimized");
BENCHMARK_CAPTURE(dtw_cells, 500band, 500, 0.1, true)->Name("BM_Dtw500Band0.1/naive");
// Each instruction set's loop at 500 × 500, no band.
BENCHMARK_CAPTURE(dtw_cells, baseline, 500, 1.0, false, ex::detail::DtwIsa::baseline)->Name("BM_Dtw500Isa/baseline");
BENCHMARK_CAPTURE(dtw_cells, avx2, 500, 1.0, false, ex::detail::DtwIsa::avx2)->Name("BM_Dtw500Isa/avx2");

// The joint mode at 500 × 500 with 3 features (x, y, z), cells per second as above.
void dtw_joint_cells(benchmark::State& state, bool naive) {
  constexpr std::size_t n = 500;
  ex::FeatureTrajectory a, b;
  a.values.resize(n, 3);
  b.values.resize(n, 3);
  for (Eigen::Index f = 0; f < 3; ++f) {
    const auto x = random_sequence(n, 1 + 2 * std::uint64_t(f)), y = random_sequence(n, 2 + 2 * std::uint64_t(f));
    a.values.col(f) = Eigen::Map<const Eigen::VectorXd>(x.data(), Eigen::Index(n));
    b.values.col(f) = Eigen::Map<const Eigen::VectorXd>(y.data(), Eigen::Index(n));
  }
  for (std::size_t k = 0; k < n; ++k) {
    a.times.push_back(double(k));
    b.times.push_back(double(k));
  }
  ex::DtwParams joint;
  joint.mode = ex::DtwMode::joint;
  for (auto _ : state)
    benchmark::DoNotOptimize(naive ? ex::dtw_joint_reference(a, b) : ex::discrepancy(a, b, joint));
  const double cells = double(state.iterations()) * double(n) * double(n);
  state.SetItemsProcessed(std::int64_t(cells));
  state.counters["cells"] = benchmark::Counter(cells, benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(dtw_joint_cells, optimized, false)->Name("BM_DtwJoint500/optimized");
BENCHMARK_CAPTURE(dtw_joint_cells, naive, true)->Name("BM_DtwJoint500/naive");

// The waxing experiment's action (10 s) and its IK-seeded genome, shared by the rollout benchmarks. The box is
// welded to the finger (the rollouts before issue 15), where contact dynamics can be switched off; the suction
// cup's free box always has them (BM_RolloutGroundTruthWithContacts times about what a suction rollout costs).
struct Waxing {
  ex::Generalization action = ex::generalize(ex::demonstrate("wax", 10, ex::DemoParams{}));  // as the experiment
  ex::ExecuteResult seeded = [this] {
    ex::ExecuteParams p;
    p.rollout.handling = ex::Handling::welded;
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
  p.handling = ex::Handling::welded;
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
    p.rollout.handling = ex::Handling::welded;  // as measured before issue 15, without contact dynamics
    p.ga.stall_generations = 100000;  // spend the whole budget
    p.threads = 0;
    benchmark::DoNotOptimize(ex::execute_action(w.action, ex::demonstration_box(), p).discrepancy);
  }
}
BENCHMARK(BM_Evolve3000Rollouts)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

int main(int argc, char** argv) { return ris::bench::ratio_main(argc, argv); }
