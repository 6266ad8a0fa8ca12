# The pictures' suites (view/): the browser replay's data is the run, frame for frame.
sbs_add_test(view_replay_test SOURCES view_replay_test.cpp LIBS sbs_view nlohmann_json::nlohmann_json TIMEOUT 60)
# The trajectory plot: size, thinning, fading, the box's path, the situation timeline.
sbs_add_test(view_trajectory_svg_test SOURCES view_trajectory_svg_test.cpp LIBS sbs_view TIMEOUT 120)
