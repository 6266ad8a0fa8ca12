# script/fuzz: builds the libFuzzer target in build-fuzz/ with clang and fuzzes parse + check +
# lint + fmt for 60 s. Label "fuzz": `ctest -LE fuzz` skips it, `ctest -L fuzz` runs only it.
add_test(NAME fuzz_lint COMMAND ${PROJECT_SOURCE_DIR}/script/fuzz)
set_tests_properties(fuzz_lint PROPERTIES LABELS fuzz TIMEOUT 600)
