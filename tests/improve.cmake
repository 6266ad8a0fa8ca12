# `sbs improve` (issue 18): rule edits as text, the Khepera's limits on numbers, the search as a
# user runs it (tiny budgets): determinism for any --jobs and shards, bad input.
sbs_add_test(improve_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/improve_test.cpp
             LIBS sbs_lab nlohmann_json::nlohmann_json TIMEOUT 600)
add_dependencies(improve_test sbs)
