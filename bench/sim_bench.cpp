// The simulated world: RGB-D frames per second at 640×480 through EGL (Mesa, surfaceless; on this VM the
// llvmpipe software rasterizer), render + read-back + flip + metric depth, and physics steps per second of the
// tabletop scene with 10 tokens and the arm (raw mj_step, and through the robot's controller), and the wall
// time of one touch.
//
// Run: build/bench/bench_sim --benchmark_format=json (frames/s and steps/s are the items_per_second counters)
#include <benchmark/benchmark.h>

#include "ris/sim/offscreen_camera.h"
#include "ris/sim/tabletop_scene.h"
#include "ris/sim/world.h"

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

// The same scene stepped by the robot's controller (servo commands with gravity and damping feed-forward, the
// pen/contact bookkeeping): what touch, point and draw run on.
void BM_ControlledStepsArmAndTokens(benchmark::State& state) {
  SimWorld world(random_token_layout(1, 10));
  const double dt = world.model().get()->opt.timestep;
  for (auto _ : state) world.wait(100 * dt);
  state.SetItemsProcessed(100 * state.iterations());
}
BENCHMARK(BM_ControlledStepsArmAndTokens)->Unit(benchmark::kMicrosecond);

// One whole touch from the home posture (plan, approach, descent to contact, retract) in wall time; going back
// home is not timed.
void BM_TouchAToken(benchmark::State& state) {
  SimWorld world(random_token_layout(1, 10));
  const Token& t = world.scene().tokens.front();
  for (auto _ : state) {
    const TouchResult r = world.touch(world.scene().token_top(t));
    if (r.status != ActionStatus::done) state.SkipWithError(("touch: " + r.message).c_str());
    state.PauseTiming();
    world.move_to(world.home());
    state.ResumeTiming();
  }
}
BENCHMARK(BM_TouchAToken)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
