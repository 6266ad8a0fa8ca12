# sbs_view: pictures of a run: the trajectory SVG, the HTML replay and the player the replay
# and the studio page share (replay_player.js, embedded at build time); a sweep's figure; the
# simulator's scaling figure (bench_sim_bench --curve-svg).
add_library(sbs_view STATIC trajectory_svg.cpp situation_timeline_svg.cpp path_simplify.cpp run_marks.cpp
            replay_html.cpp sweep_svg.cpp summary_svg.cpp compare_svg.cpp svg_canvas.cpp scaling_svg.cpp)
target_include_directories(sbs_view PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbs_view PUBLIC sbs_sim sbs_lab fmt::fmt)
sbs_embed(sbs_view replay_player_js ${CMAKE_CURRENT_SOURCE_DIR}/replay_player.js)
sbs_embed(sbs_view replay_html_js ${CMAKE_CURRENT_SOURCE_DIR}/replay_html.js)
