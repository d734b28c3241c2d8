# Google Benchmark suite (see RESULTS.md; run with bench/run.sh).
find_package(benchmark REQUIRED)

add_executable(dosator_bench bench_main.cpp)
target_link_libraries(dosator_bench PRIVATE dosator_engine dosator_warnings benchmark::benchmark)

# Prints the PackingReport of dense_random_packing (coordination, overlaps, time) for given N.
add_executable(dosator_packing_report packing_report.cpp)
target_link_libraries(dosator_packing_report PRIVATE dosator_engine dosator_warnings)
