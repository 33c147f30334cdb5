// The whole robot: one Token Test command answered in the simulated world, as text (perceive the 20 tokens,
// predict, recognize, touch with the arm, return home), and its perception alone (render + depth segmentation +
// features). The robot was taught the 19 tokens of the Token Test's training (seed 1) from the camera.
//
// Run: build/bench/bench_robot --benchmark_format=json
#include <benchmark/benchmark.h>

#include "ris/experiments/token_test.h"
#include <unistd.h>

namespace {

using namespace ris;

// The taught robot, once for all benchmarks (teaching runs the training phase through the State Machine).
struct Taught {
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("ris_bench_robot_" + std::to_string(::getpid()));
  grounding::Store store;
  std::unique_ptr<inference::Predictor> predictor = inference::make_predictor("contextual");
  sim::SimWorld world{sim::token_test_layout(1)};
  std::optional<robot::SimRobot> robot;
  Taught() : store((std::filesystem::create_directories(dir), dir / "k.db")) {
    experiments::TokenTestParams p;
    p.speech = false, p.confirm = false, p.items = 1, p.imagine = false;
    p.skip_sweeps();
    experiments::run_token_test(p, dir / "taught.db");
    grounding::Store taught(dir / "taught.db");
    store.append(taught.cloud());
    robot.emplace(world, store, *predictor);
  }
  ~Taught() { std::filesystem::remove_all(dir); }
};
Taught& taught() {
  static Taught t;
  return t;
}

void BM_TokenTestCommand(benchmark::State& state) {
  auto& t = taught();
  dialogue::StateMachine machine(*t.robot, {.confirm = false});
  for (auto _ : state) {
    const dialogue::Turn turn = machine.hear("touch the small black circle and the large yellow square");
    if (!turn.outcome.ok) state.SkipWithError(turn.reply.c_str());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TokenTestCommand)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PerceiveTwentyTokens(benchmark::State& state) {
  auto& t = taught();
  vision::ImageSegmenter segmenter(sim::tabletop_segmentation());
  for (auto _ : state) {
    const robot::Perception p = robot::perceive(t.world, segmenter);
    if (p.seg.objects.size() != 20) state.SkipWithError("expected 20 tokens");
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PerceiveTwentyTokens)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
