// The simulated world: RGB-D frames per second at 640×480 through EGL (Mesa, surfaceless; on this VM the
// llvmpipe software rasterizer), render + read-back + flip + metric depth, and physics steps per second of the
// tabletop scene with 10 tokens and the arm.
//
// Run: build/bench/bench_sim --benchmark_format=json (frames/s and steps/s are the items_per_second counters)
#include <benchmark/benchmark.h>

#include "ris/sim/offscreen_camera.h"
#include "ris/sim/tabletop_scene.h"

namespace {

using namespace ris::sim;

void BM_RenderRgbd640x480(benchmark::State& state) {
  const TabletopScene scene = random_token_layout(1, 10);
  const Model model = Model::from_xml(scene.mjcf());
  Data data(model);
  mj_forward(model.get(), data.get());
  OffscreenCamera camera(model, "rgbd", 640, 480);
  ris::vision::Frame frame;
  for (auto _ : state) {
    camera.render(model, data, frame);
    benchmark::DoNotOptimize(frame.bgr.data);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RenderRgbd640x480)->Unit(benchmark::kMillisecond)->UseRealTime();  // llvmpipe renders on other threads

void BM_PhysicsStepTokens(benchmark::State& state) {
  const Model model = Model::from_xml(random_token_layout(1, 10).mjcf());
  Data data(model);
  for (auto _ : state) mj_step(model.get(), data.get());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PhysicsStepTokens)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
