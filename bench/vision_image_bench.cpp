// 2D segmentation and all 23 features of one 640×480 frame with 6 objects, single-threaded (OpenCV's own
// threads off): the optimized ImageSegmenter (buffers reused across frames) against the straightforward
// reference pipeline, in the same run. The thesis' loop ran at 20 ms per frame.
//
// Run: build/bench/bench_vision_image [--benchmark_format=json]; the naive/optimized ratios print at the end.
#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>

#include "ratio_main.h"
#include "reference/reference.h"
#include "ris/vision/image_segmentation.h"
#include "support/synthetic_images.h"

namespace {

using ris::vision::ImageSegmenter;
using ris::vision::SegmentationMethod;
using ris::vision::SegmentationParams;

SegmentationParams params_for(SegmentationMethod m) { return ris::test::blue_object_params(m); }

void run_optimized(benchmark::State& state, SegmentationMethod m) {
  const cv::Mat frame = ris::test::six_object_frame();
  ImageSegmenter seg(params_for(m));
  ris::vision::Frame f;
  f.bgr = frame;
  ris::vision::ImageSegmentation out;
  for (auto _ : state) {
    seg.segment(f, out);
    benchmark::DoNotOptimize(out.objects.data());
  }
  if (out.objects.size() != 6) state.SkipWithError("expected 6 objects");
  state.counters["objects"] = double(out.objects.size());
}

void run_naive(benchmark::State& state, SegmentationMethod m) {
  const cv::Mat frame = ris::test::six_object_frame();
  const SegmentationParams p = params_for(m);
  std::size_t n = 0;
  for (auto _ : state) {
    const auto out = ris::vision::segment_reference(frame, p);
    n = out.objects.size();
    benchmark::DoNotOptimize(out.objects.data());
  }
  if (n != 6) state.SkipWithError("expected 6 objects");
  state.counters["objects"] = double(n);
}

BENCHMARK_CAPTURE(run_optimized, rgb, SegmentationMethod::rgb_subtraction)->Name("BM_Image640x480_rgb/optimized")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run_naive, rgb, SegmentationMethod::rgb_subtraction)->Name("BM_Image640x480_rgb/naive")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run_optimized, hsv, SegmentationMethod::hsv_hue)->Name("BM_Image640x480_hsv/optimized")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run_naive, hsv, SegmentationMethod::hsv_hue)->Name("BM_Image640x480_hsv/naive")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run_optimized, canny, SegmentationMethod::canny)->Name("BM_Image640x480_canny/optimized")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(run_naive, canny, SegmentationMethod::canny)->Name("BM_Image640x480_canny/naive")->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(0);  // single-threaded, as the figure is stated
  return ris::bench::ratio_main(argc, argv);
}
