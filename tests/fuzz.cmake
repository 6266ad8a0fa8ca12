# Fuzzing in two sizes (docs/lint.md, "Fuzzing").
#
# fuzz_lint (CI): the libFuzzer target's body (fuzz/lint_fuzz.cpp) built with the normal
# compiler into a replay driver: the fixed corpus (fuzz/corpus/, rules/, tests/golden/) once,
# then 20000 mutants drawn with a fixed seed. The same inputs every run, no second build tree,
# well under a minute; label "fuzz".
add_executable(sbs_fuzz_lint_replay ${PROJECT_SOURCE_DIR}/fuzz/lint_fuzz.cpp ${PROJECT_SOURCE_DIR}/fuzz/lint_fuzz_replay.cpp)
target_link_libraries(sbs_fuzz_lint_replay PRIVATE sbs_lang)
add_test(NAME fuzz_lint
         COMMAND sbs_fuzz_lint_replay --mutants 20000 --seed 1 --input-timeout 60
                 ${PROJECT_SOURCE_DIR}/fuzz/corpus ${PROJECT_SOURCE_DIR}/rules ${PROJECT_SOURCE_DIR}/tests/golden
         WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(fuzz_lint PROPERTIES LABELS fuzz TIMEOUT 300)

# fuzz_lint_long (-DSBS_FUZZ_LONG=ON, or run script/fuzz by hand): script/fuzz builds the
# libFuzzer target with clang and AddressSanitizer in build-fuzz/ and fuzzes, coverage-guided,
# for FUZZ_SECONDS (60). It compiles and fuzzes on both cores for minutes: RUN_SERIAL and
# PROCESSORS 2 keep ctest -j from starving the other suites beside it.
option(SBS_FUZZ_LONG "register script/fuzz (clang, libFuzzer, ASan) as the test fuzz_lint_long" OFF)
if(SBS_FUZZ_LONG)
  add_test(NAME fuzz_lint_long COMMAND ${PROJECT_SOURCE_DIR}/script/fuzz)
  set_tests_properties(fuzz_lint_long PROPERTIES LABELS "fuzz;fuzz_long" TIMEOUT 3600 RUN_SERIAL TRUE PROCESSORS 2)
endif()
