# Google Benchmark programs. Run: build/bench/bench_inference --benchmark_format=json (see the README).
add_executable(bench_inference inference_bench.cpp)
target_link_libraries(bench_inference PRIVATE ris::inference benchmark::benchmark ris_warnings)
