# The benchmarks' command lines (bench/): bench_sim_bench's and bench_studio_bench's usage
# errors, before any work (both are built with SBS_BENCH=OFF too).
add_test(NAME bench_flags_test COMMAND ${CMAKE_CURRENT_LIST_DIR}/bench_flags_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(bench_flags_test PROPERTIES TIMEOUT 60)
