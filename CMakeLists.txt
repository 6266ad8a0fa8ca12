cmake_minimum_required(VERSION 3.20)
project(sbs LANGUAGES CXX VERSION 0.1.0)

# One project, seven libraries, one executable:
#   sbs_lang <- sbs_runtime <- sbs_sim, sbs_robot; sbs_sim <- sbs_lab <- sbs_view;
#   sbs_view <- sbs_studio; all <- sbs (cli)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(SBS_FUZZ "build the libFuzzer targets (needs clang)" OFF)
# CI's test build turns it off (script/test): then only the benchmark a test runs is built
# (bench_sim_bench, whose flags tests/bench_flags_test.sh checks).
option(SBS_BENCH "build every benchmark program (bench/)" ON)
# CI's test build turns it off (script/test): -g does not change the code, and a fresh build
# is then faster.
option(SBS_DEBUG_INFO "compile with debug information (-g)" ON)
if(NOT SBS_DEBUG_INFO)
  string(REGEX REPLACE "(^| )-g( |$)" " " CMAKE_CXX_FLAGS_RELWITHDEBINFO "${CMAKE_CXX_FLAGS_RELWITHDEBINFO}")
  string(REGEX REPLACE "(^| )-g( |$)" " " CMAKE_C_FLAGS_RELWITHDEBINFO "${CMAKE_C_FLAGS_RELWITHDEBINFO}")
endif()

# Debian's packages; pegtl installs its config under /usr/share/pegtl/cmake.
find_package(pegtl 3.2 REQUIRED CONFIG PATHS /usr/share/pegtl/cmake)
find_package(fmt 9 REQUIRED)
find_package(doctest REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(Threads REQUIRED)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
find_package(httplib 0.11 REQUIRED)  # cmake/Findhttplib.cmake: Debian's pkg-config file
include(embed)
include(box2d)  # cmake/box2d.cmake: Debian's Box2D source with our patches, static

add_compile_options(-Wall -Wextra -Wpedantic)

add_subdirectory(lang)
add_subdirectory(runtime)
add_subdirectory(sim)
add_subdirectory(lab)
add_subdirectory(view)
add_subdirectory(robot)
add_subdirectory(lsp)
add_subdirectory(studio)
add_subdirectory(cli)
add_subdirectory(python)  # the Python module, when pybind11 is found (docs/python.md)
add_subdirectory(bench)
if(SBS_FUZZ)
  add_subdirectory(fuzz)
endif()

enable_testing()
add_subdirectory(tests)
include(cmake/install.cmake)
