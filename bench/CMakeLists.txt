# Benchmark programs: each bench/*.cpp is one executable that prints figures (medians, ratios).
file(GLOB sbs_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT SBS_BENCH)  # only the ones a test runs (tests/bench.cmake)
  set(sbs_bench_sources ${CMAKE_CURRENT_SOURCE_DIR}/sim_bench.cpp ${CMAKE_CURRENT_SOURCE_DIR}/studio_bench.cpp)
endif()
foreach(src ${sbs_bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(bench_${name} ${src})
  target_link_libraries(bench_${name} PRIVATE sbs_lang sbs_runtime sbs_sim sbs_lab sbs_robot sbs_studio fmt::fmt)
  set_target_properties(bench_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endforeach()

# bench_sim_bench runs Enki (Debian's libenki-dev, script/bootstrap --test) beside sbs for the speed
# ratio. Found by hand: enki's own CMake config also looks for Qt5 (its viewer), noisily.
find_path(SBS_ENKI_INCLUDE_DIR enki/PhysicalEngine.h)
find_library(SBS_ENKI_LIBRARY enki)
if(SBS_ENKI_INCLUDE_DIR AND SBS_ENKI_LIBRARY)
  target_include_directories(bench_sim_bench SYSTEM PRIVATE ${SBS_ENKI_INCLUDE_DIR})
  target_link_libraries(bench_sim_bench PRIVATE ${SBS_ENKI_LIBRARY})
  target_compile_definitions(bench_sim_bench PRIVATE SBS_HAVE_ENKI=1)
else()
  message(STATUS "libenki-dev not found: bench_sim_bench runs without Enki")
  target_compile_definitions(bench_sim_bench PRIVATE SBS_HAVE_ENKI=0)
endif()
target_compile_definitions(bench_sim_bench PRIVATE SBS_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Its scaling figure (--curve-svg, view/scaling_svg.hpp) names the commit it was measured on.
target_link_libraries(bench_sim_bench PRIVATE sbs_view)
target_sources(bench_sim_bench PRIVATE ${PROJECT_BINARY_DIR}/generated/sbs_build_commit.cpp)
add_dependencies(bench_sim_bench sbs_build_commit)
target_include_directories(bench_sim_bench PRIVATE ${PROJECT_SOURCE_DIR}/cli)
# The world-range scans share their scenes with tests/sim_world_ranges_test.cpp.
if(TARGET bench_world_ranges_bench)
  target_compile_definitions(bench_world_ranges_bench PRIVATE SBS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
