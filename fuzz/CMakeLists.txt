# libFuzzer targets (clang only): configure with -DSBS_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ and
# CMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link,address so that the libraries are instrumented;
# script/fuzz does exactly that in build-fuzz/.
add_executable(sbs_fuzz_lint lint_fuzz.cpp)
target_link_libraries(sbs_fuzz_lint PRIVATE sbs_lang)
target_compile_options(sbs_fuzz_lint PRIVATE -fsanitize=fuzzer,address)
target_link_options(sbs_fuzz_lint PRIVATE -fsanitize=fuzzer,address)
