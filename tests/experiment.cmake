# The experiment batch: statistics, seeds, shards, JSON and merge on synthetic trial results
# (fast), and small real batches on the simulator: thread count and sharding do not change the
# results (a few seconds).
sbs_add_test(experiment_stats_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/experiment_stats_test.cpp
             LIBS sbs_lab nlohmann_json::nlohmann_json TIMEOUT 60)
sbs_add_test(experiment_batch_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/experiment_batch_test.cpp
             LIBS sbs_lab nlohmann_json::nlohmann_json TIMEOUT 300)
