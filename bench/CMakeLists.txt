# Google Benchmark programs. Run: build/bench/bench_inference --benchmark_format=json (see the README).
add_executable(bench_inference inference_bench.cpp)
target_link_libraries(bench_inference PRIVATE ris::inference benchmark::benchmark ris_warnings)
add_executable(bench_vision_image vision_image_bench.cpp)
target_include_directories(bench_vision_image PRIVATE ${PROJECT_SOURCE_DIR}/test)
target_link_libraries(bench_vision_image PRIVATE ris::vision benchmark::benchmark ris_warnings)
add_executable(bench_vision_cloud vision_cloud_bench.cpp)
target_link_libraries(bench_vision_cloud PRIVATE ris::vision benchmark::benchmark ris_warnings)
