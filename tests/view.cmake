# The pictures' suites (view/): the browser replay's data is the run, frame for frame.
sbs_add_test(view_replay_test SOURCES view_replay_test.cpp LIBS sbs_view nlohmann_json::nlohmann_json TIMEOUT 60)
