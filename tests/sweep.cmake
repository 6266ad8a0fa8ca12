# Sweeps (sbs sweep): lists, ranges, the grid, shards, JSON, merge and the figure on synthetic
# results (fast); then the command on short trials: bad input, a point equals sbs experiment,
# two files equal sbs compare, shards merged equal the unsharded sweep.
sbs_add_test(sweep_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/sweep_test.cpp
             LIBS sbs_lab sbs_view nlohmann_json::nlohmann_json TIMEOUT 300)
add_dependencies(sweep_test sbs)
