# The `sbs` command as a user runs it: every subcommand's error paths (table-driven, the real
# binary), the shared output writer, scenario and merge errors, and the examples of the docs.
sbs_add_test(cli_errors_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/cli_errors_test.cpp
             LIBS nlohmann_json::nlohmann_json TIMEOUT 300)
add_dependencies(cli_errors_test sbs)
sbs_add_test(cli_doc_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/cli_doc_test.cpp TIMEOUT 300)
add_dependencies(cli_doc_test sbs)
sbs_add_test(cli_input_errors_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/cli_input_errors_test.cpp
             LIBS sbs_lab nlohmann_json::nlohmann_json TIMEOUT 60)
sbs_add_test(cli_output_file_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/cli_output_file_test.cpp LIBS sbs_lang TIMEOUT 60)
sbs_add_test(cli_outputs_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/cli_outputs_test.cpp TIMEOUT 300)
add_dependencies(cli_outputs_test sbs)
sbs_add_test(cli_run_summary_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/cli_run_summary_test.cpp TIMEOUT 300)
add_dependencies(cli_run_summary_test sbs)
# The man pages rendered by man, as a person reads them (tests/man_pages_test.sh).
add_test(NAME man_pages_test COMMAND ${CMAKE_CURRENT_LIST_DIR}/man_pages_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
# script/demo on the built sbs, 2 trials a situation: its files and its closing comparison.
add_test(NAME demo_test COMMAND ${CMAKE_CURRENT_LIST_DIR}/demo_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(demo_test PROPERTIES TIMEOUT 600)
