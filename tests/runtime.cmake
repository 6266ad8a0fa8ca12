# The runtime: percepts, recognizer, actions, controller, trace, hot reload (docs/runtime.md).
sbs_add_test(runtime_recognizer_test SOURCES runtime_recognizer_test.cpp LIBS sbs_runtime TIMEOUT 60)
sbs_add_test(runtime_actions_test SOURCES runtime_actions_test.cpp LIBS sbs_runtime TIMEOUT 60)
sbs_add_test(runtime_reload_test SOURCES runtime_reload_test.cpp LIBS sbs_runtime TIMEOUT 60)
sbs_add_test(runtime_sim_test SOURCES runtime_sim_test.cpp LIBS sbs_view TIMEOUT 120)
sbs_add_test(runtime_model_test SOURCES runtime_model_test.cpp LIBS sbs_runtime TIMEOUT 60)
# Robot models as data: robots/*.toml, the loader and its messages.
sbs_add_test(runtime_model_file_test SOURCES runtime_model_file_test.cpp LIBS sbs_runtime TIMEOUT 60)
sbs_add_test(runtime_toml_reader_test SOURCES runtime_toml_reader_test.cpp LIBS sbs_runtime tomlplusplus::tomlplusplus TIMEOUT 60)
# Thresholds in mm on each robot model, the controller's raw thresholds and speed limit.
sbs_add_test(runtime_proximity_levels_test SOURCES runtime_proximity_levels_test.cpp LIBS sbs_runtime TIMEOUT 60)
