// The simulated world: RGB-D frames per second at 640×480 through EGL (Mesa, surfaceless; on this VM the
// llvmpipe software rasterizer), render + read-back + flip + metric depth, and physics steps per second of the
// tabletop scene with 10 tokens and the arm (raw mj_step, and through the robot's controller), the wall
// time of one touch, the realistic world's frames (the sensor model) and a hand-eye calibration.
//
// Run: build/bench/bench_sim --benchmark_format=json (frames/s and steps/s are the items_per_second counters)
#include <benchmark/benchmark.h>

#include "ris/sim/hand_eye.h"
#include "ris/sim/offscreen_camera.h"
#include "ris/sim/sensor_model.h"
#include "ris/sim/tabletop_scene.h"
#include "ris/sim/world.h"
#include "ris/vision/image_segmentation.h"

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

// The realistic world's frame: the rendering seen through the sensor model (resampling to the true intrinsics,
// the depth sensor's noise, quantization, shadow and dropouts, the colour camera's blur, vignetting, drift and
// noise).
void BM_RenderRealisticRgbd640x480(benchmark::State& state) {
  TabletopScene scene = random_token_layout(1, 10);
  scene.world = WorldKind::realistic;
  SimWorld world(scene);
  for (auto _ : state) benchmark::DoNotOptimize(world.render().bgr.data);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RenderRealisticRgbd640x480)->Unit(benchmark::kMillisecond)->UseRealTime();

// The realistic world's tabletop segmentation of one such frame (the depth smoothed, the plane, the colour
// outline, the features), single-threaded, the frame rendered once.
void BM_SegmentRealisticFrame640x480(benchmark::State& state) {
  TabletopScene scene = random_token_layout(1, 10);
  scene.world = WorldKind::realistic;
  SimWorld world(scene);
  const ris::vision::Frame frame = world.render();
  ris::vision::ImageSegmenter segmenter(tabletop_segmentation(WorldKind::realistic));
  ris::vision::ImageSegmentation out;
  for (auto _ : state) {
    segmenter.segment(frame, out);
    benchmark::DoNotOptimize(out.objects.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SegmentRealisticFrame640x480)->Unit(benchmark::kMillisecond);

// The sensor model alone on a 640x480 frame.
void BM_SensorModel640x480(benchmark::State& state) {
  ris::vision::Frame ideal, out;
  ideal.bgr.create(480, 640, CV_8UC3);
  ideal.bgr.setTo(cv::Scalar(120, 130, 140));
  ideal.depth.create(480, 640, CV_32FC1);
  ideal.depth.setTo(0.8f);
  ideal.depth(cv::Rect(200, 150, 100, 100)).setTo(0.75f);
  const auto k = ris::vision::PinholeIntrinsics::from_fovy(640, 480, 45.0);
  SensorModel sensor({}, {}, 1);
  for (auto _ : state) {
    sensor.apply(ideal, k, k, out);
    benchmark::DoNotOptimize(out.depth.data);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SensorModel640x480)->Unit(benchmark::kMillisecond);

// A whole hand-eye calibration (90 postures, the marker seen and the fit), wall time.
void BM_HandEyeCalibration(benchmark::State& state) {
  TabletopScene scene = randomize_view(TabletopScene{}, 2);
  scene.world = WorldKind::realistic;
  for (auto _ : state) benchmark::DoNotOptimize(calibrate_hand_eye(scene).rms_px);
}
BENCHMARK(BM_HandEyeCalibration)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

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
