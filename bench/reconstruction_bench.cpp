// Object Reconstruction of the drawing experiment's four thesis queries (7.2) at the thesis' parameters
// (steady-state GA: tournament 3, mutation 0.7, stop after 50 generations without improvement; population 30,
// 8 corners, two-level scheme on a 64 px visual cache, 100×100 canvas), one core, fitness evaluated on the
// calling thread: prediction (contextual) + evolution + final measurement per iteration. Also CMA-ES on the
// same targets, and one fitness evaluation (render + measure) alone. The figure to reach: ≤ 2 s per query.
//
// Run: build/bench/bench_reconstruction --benchmark_format=json
#include <benchmark/benchmark.h>

#include "ris/experiments/drawing.h"
#include "ris/reconstruction/shape_problem.h"

namespace {

using namespace ris;

const grounding::SemanticPointCloud& cloud() {
  static const grounding::SemanticPointCloud c = [] {
    experiments::DrawingParams p;
    return experiments::drawing_cloud(experiments::make_drawing_dataset(p), p.image_size);
  }();
  return c;
}

void BM_Imagine(benchmark::State& state, evolution::Optimizer optimizer) {
  const auto& words = experiments::drawing_thesis_queries()[static_cast<std::size_t>(state.range(0))];
  auto predictor = inference::make_predictor("contextual");
  reconstruction::ReconstructionParams params;
  params.optimizer = optimizer;
  double error = 0.0, evaluations = 0.0;
  for (auto _ : state) {
    const auto q = experiments::imagine_query(cloud(), words, *predictor, 100, 100, params);
    error = q.result.mean_error;
    evaluations = double(q.result.evaluations);
  }
  state.SetLabel(words[0] + " " + words[1]);
  state.counters["mean_error"] = error;
  state.counters["evaluations"] = evaluations;
}
BENCHMARK_CAPTURE(BM_Imagine, ga, evolution::Optimizer::thesis_ga)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Imagine, cmaes, evolution::Optimizer::cmaes)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

void BM_ShapeFitness(benchmark::State& state) {
  reconstruction::ShapeTarget t;
  t.names = {"area", "rectangularity", "h_mean"};
  t.values = Eigen::Vector3d(300, 0.8, 240);
  const reconstruction::ShapeProblem prob(t, reconstruction::Canvas{64, 64}, 8, cv::Scalar(255, 0, 0));
  const pagmo::vector_double x = {10, 10, 40, 12, 50, 30, 45, 50, 30, 55, 15, 45, 8, 30, 9, 20};
  for (auto _ : state) benchmark::DoNotOptimize(prob.fitness(x));
}
BENCHMARK(BM_ShapeFitness)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
