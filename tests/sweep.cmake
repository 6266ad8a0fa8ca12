# Sweeps (sbs sweep): lists, ranges, the grid, shards, JSON, merge and the figure on synthetic
# results (fast); then the command on short trials: bad input, a point equals sbs experiment,
# two files equal sbs compare, shards merged equal the unsharded sweep.
sbs_add_test(sweep_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/sweep_test.cpp
             LIBS sbs_lab sbs_view nlohmann_json::nlohmann_json TIMEOUT 300)
add_dependencies(sweep_test sbs)
# script/figures (every figure of docs/img) end to end on a scratch folder, one short trial a point.
add_test(NAME script_figures COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/script_figures_test.sh ${PROJECT_SOURCE_DIR}
                                     ${PROJECT_BINARY_DIR})
set_tests_properties(script_figures PROPERTIES TIMEOUT 300)
# script/study-tables (docs/results.md's study tables from the sweeps' JSON) on a tiny real sweep.
find_program(SBS_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SBS_SYSTEM_PYTHON3)
  add_test(NAME study_tables_test
           COMMAND ${SBS_SYSTEM_PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/study_tables_test.py --sbs $<TARGET_FILE:sbs>
                   --source ${PROJECT_SOURCE_DIR} --out ${PROJECT_BINARY_DIR})
  set_tests_properties(study_tables_test PROPERTIES TIMEOUT 300)
else()
  message(WARNING "python3 missing: study_tables_test is not registered")
endif()
