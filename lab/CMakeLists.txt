# sbs_lab: the batch studies over sbs_sim: experiments and their report, paired comparisons and
# their statistics, the search for a better rule file, sweeps over a grid of [physics] keys.
add_library(sbs_lab STATIC batch_stop.cpp experiment.cpp experiment_report.cpp part_records.cpp compare.cpp paired_stats.cpp
                           trial_json.cpp sweep.cpp sweep_report.cpp scenario_bounds.cpp
                           improve.cpp improve_batch.cpp improve_report.cpp)
target_include_directories(sbs_lab PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbs_lab PUBLIC sbs_sim sbs_lang nlohmann_json::nlohmann_json fmt::fmt)
