# The pictures' suites (view/): the browser replay's data is the run, frame for frame.
sbs_add_test(view_replay_test SOURCES view_replay_test.cpp LIBS sbs_view nlohmann_json::nlohmann_json TIMEOUT 60)
# The trajectory plot: size, thinning, fading, the box's path, the situation timeline.
sbs_add_test(view_trajectory_svg_test SOURCES view_trajectory_svg_test.cpp LIBS sbs_view TIMEOUT 120)
# The replay and the plot in a real browser (headless Chromium via Selenium): the timeline's
# strips, events, and a click that moves the time; the boxes at the goal as it plays and seeks;
# the title, the controls above the arena, legend and controls inside 1000 and 1500 px; the
# folded robot list; every text of the SVG inside its picture and a 1000 px window.
find_program(SBS_CHROMEDRIVER chromedriver)
find_program(SBS_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SBS_CHROMEDRIVER AND SBS_SYSTEM_PYTHON3)
  add_test(NAME view_replay_browser_test
           COMMAND ${SBS_SYSTEM_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/view_replay_browser_test.py
                   --sbs $<TARGET_FILE:sbs> --source ${PROJECT_SOURCE_DIR} --out ${PROJECT_BINARY_DIR}
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(view_replay_browser_test PROPERTIES TIMEOUT 300)
endif()
# The batch's summary figure: success, times, changes to scale; sbs experiment writes it.
sbs_add_test(view_summary_svg_test SOURCES view_summary_svg_test.cpp LIBS sbs_view nlohmann_json::nlohmann_json TIMEOUT 120)
add_dependencies(view_summary_svg_test sbs)
# The simulator's scaling figure (bench_sim_bench --curve-svg): points, gaps, legend, from given numbers.
sbs_add_test(view_scaling_svg_test SOURCES view_scaling_svg_test.cpp LIBS sbs_view TIMEOUT 60)
