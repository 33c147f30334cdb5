# Google Benchmark programs. Run: build/bench/bench_inference --benchmark_format=json (see the README).

# ris_add_bench(NAME SOURCE DEPS...): build/bench/bench_<NAME> from SOURCE, linked with DEPS.
function(ris_add_bench name source)
  add_executable(bench_${name} ${source})
  target_include_directories(bench_${name} PRIVATE ${PROJECT_SOURCE_DIR}/test)
  target_link_libraries(bench_${name} PRIVATE ${ARGN} benchmark::benchmark ris_warnings)
  # A smoke run of every benchmark in the suite (label bench): one short round each, so that a benchmark that
  # breaks fails the tests. The figures come from full runs (see the README), not from this.
  add_test(NAME bench.${name} COMMAND bench_${name} --benchmark_min_time=0.001 --benchmark_format=json
                                      --benchmark_out=${CMAKE_CURRENT_BINARY_DIR}/bench_${name}_smoke.json)
  set_tests_properties(bench.${name} PROPERTIES LABELS bench TIMEOUT 600 FIXTURES_SETUP bench_json)
endfunction()

ris_add_bench(inference inference_bench.cpp ris::inference)
ris_add_bench(vision_image vision_image_bench.cpp ris::vision ris_reference)
ris_add_bench(vision_cloud vision_cloud_bench.cpp ris::cloud ris_reference)
ris_add_bench(reconstruction reconstruction_bench.cpp ris::experiments)
ris_add_bench(sim sim_bench.cpp ris::sim)
ris_add_bench(execution execution_bench.cpp ris::execution ris_reference)
ris_add_bench(speech speech_bench.cpp ris::speech ris::dialogue)
ris_add_bench(robot robot_bench.cpp ris::experiments)
ris_add_bench(store store_bench.cpp ris::inference fmt::fmt)
if(TARGET ris)
  ris_add_bench(startup startup_bench.cpp ris::core)
  target_compile_definitions(bench_startup PRIVATE RIS_BINARY="$<TARGET_FILE:ris>")
  add_dependencies(bench_startup ris)
endif()

# Not a benchmark and no smoke test: the README's speed tables (its <!-- bench:ID --> blocks), docs/benchmarks.md and
# the growth figures, from the JSON the benchmark programs wrote (scripts/run bench runs them all, then this).
add_executable(bench_report report.cpp)
target_link_libraries(bench_report PRIVATE ris::experiments opencv_imgcodecs nlohmann_json::nlohmann_json fmt::fmt
                                           ris_warnings)
# bench.report: the tables and figures from the smoke runs' JSON, after every bench.* case.
add_test(NAME bench.report
         COMMAND ${CMAKE_COMMAND} -DREPORT=$<TARGET_FILE:bench_report> -DIN=${CMAKE_CURRENT_BINARY_DIR}
                 -DREADME=${PROJECT_SOURCE_DIR}/README.md -DWORK=${CMAKE_CURRENT_BINARY_DIR}/report_test
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/report_test.cmake)
set_tests_properties(bench.report PROPERTIES LABELS bench FIXTURES_REQUIRED bench_json TIMEOUT 120)
