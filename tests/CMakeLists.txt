# doctest suites, one per stage, run by ctest. Each area keeps its suites in its own fragment
# (tests/<area>.cmake) so that areas can grow without touching each other.

add_library(sbs_doctest_main STATIC doctest_main.cpp test_paths.cpp)
target_link_libraries(sbs_doctest_main PUBLIC doctest::doctest)
target_compile_definitions(sbs_doctest_main PRIVATE
  SBS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SBS_TEST_BINARY_DIR="${PROJECT_BINARY_DIR}")
# The suites' own code is compiled at -Og: most of a suite's compile time is optimising its
# CHECKs (-O2: twice as long), while the libraries under test keep the build type's -O2.
set(sbs_test_options -Og)
target_compile_options(sbs_doctest_main PRIVATE ${sbs_test_options})

# sbs_add_test(NAME SOURCES... LIBS... [TIMEOUT s]): one doctest executable (main included),
# registered with ctest; it runs in build/ with SBS_SOURCE_DIR and SBS_BINARY_DIR (test_paths.hpp).
function(sbs_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE sbs_doctest_main ${T_LIBS})
  target_compile_options(${name} PRIVATE ${sbs_test_options} -include ${CMAKE_CURRENT_SOURCE_DIR}/test_paths.hpp)
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  if(T_TIMEOUT)
    set_tests_properties(${name} PROPERTIES TIMEOUT ${T_TIMEOUT})
  endif()
endfunction()

file(GLOB sbs_test_fragments CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(fragment ${sbs_test_fragments})
  include(${fragment})
endforeach()
