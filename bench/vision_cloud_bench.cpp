// Google Benchmark: 3D object segmentation (thesis 4.1.2) of one synthetic Kinect-like frame, end to end.
//
// Conditions: a 640 × 480 organized cloud (307,200 points, ~2 % NaN dropouts and ~18 % of pixels seeing nothing)
// from make_synthetic_tabletop() with its default seed: a table 0.8–1.2 m away and three objects on it; default
// CloudSegmentationParams (1 cm voxels, RANSAC planes at 1 cm, tolerance 2 × resolution), intrinsics given.
// Single-threaded. "optimized" is CloudSegmenter reused across frames (its buffers persist); "naive" is
// segment_cloud_naive() (stock PCL stages with copies between them). Run:
//   build/bench/bench_vision_cloud --benchmark_format=json (the naive/optimized ratios print on stderr at the end)
#include <benchmark/benchmark.h>

#include "ratio_main.h"

#include "reference/reference.h"
#include "ris/cloud/segmentation.h"
#include "ris/cloud/synthetic_tabletop.h"

namespace {

using namespace ris::cloud;

const SyntheticTabletop& frame() {
  static const SyntheticTabletop s = make_synthetic_tabletop();
  return s;
}

void report(benchmark::State& state, const CloudSegmentation& out) {
  state.counters["points"] = static_cast<double>(out.input_points);
  state.counters["voxels"] = static_cast<double>(out.voxel_points);
  state.counters["objects"] = static_cast<double>(out.objects.size());
}

void BM_CloudSegmentationOptimized(benchmark::State& state) {
  CloudSegmentationParams params;
  params.mesh = state.range(0) != 0;
  CloudSegmenter segmenter(params);
  CloudSegmentation out;
  for (auto _ : state) {
    segmenter.segment(frame().cloud, out, frame().intrinsics);
    benchmark::DoNotOptimize(out.objects.data());
  }
  report(state, out);
}
BENCHMARK(BM_CloudSegmentationOptimized)->Name("BM_Cloud307k/optimized")->ArgName("mesh")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_CloudSegmentationNaive(benchmark::State& state) {
  CloudSegmentationParams params;
  params.mesh = state.range(0) != 0;
  CloudSegmentation out;
  for (auto _ : state) {
    out = segment_cloud_naive(frame().cloud, params, frame().intrinsics);
    benchmark::DoNotOptimize(out.objects.data());
  }
  report(state, out);
}
BENCHMARK(BM_CloudSegmentationNaive)->Name("BM_Cloud307k/naive")->ArgName("mesh")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_SyntheticTabletop(benchmark::State& state) {
  for (auto _ : state) {
    SyntheticTabletop s = make_synthetic_tabletop();
    benchmark::DoNotOptimize(s.cloud.data());
  }
}
BENCHMARK(BM_SyntheticTabletop)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) { return ris::bench::ratio_main(argc, argv); }
