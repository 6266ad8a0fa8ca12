# Evidence (issue 17): runtime coverage, sbs lint --runs, sbs compare and its statistics.
sbs_add_test(evidence_stats_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/evidence_stats_test.cpp
             LIBS sbs_lab nlohmann_json::nlohmann_json TIMEOUT 60)
sbs_add_test(evidence_coverage_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/evidence_coverage_test.cpp
             LIBS sbs_lab nlohmann_json::nlohmann_json TIMEOUT 300)
