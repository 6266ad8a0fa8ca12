# sbs_sim: the Box2D arena and simulated Kheperas; scenarios (TOML).
file(GLOB sbs_sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The sources that include Box2D's headers, compiled once for each Box2D (sbs_sim and
# sbs_sim_reference below); the others once, into sbs_sim_common's objects that both share
# (they cannot include Box2D: it is not on their include path).
set(sbs_sim_box2d_sources box2d_step_timer.cpp robot_scene.cpp scenario_bodies.cpp sim_model.cpp simulated_robot.cpp
                          simulated_robot_sensors.cpp world.cpp)
list(TRANSFORM sbs_sim_box2d_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
list(REMOVE_ITEM sbs_sim_sources ${sbs_sim_box2d_sources})
add_library(sbs_sim_common OBJECT ${sbs_sim_sources})
target_include_directories(sbs_sim_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbs_sim_common PUBLIC sbs_runtime tomlplusplus::tomlplusplus fmt::fmt)
add_library(sbs_sim STATIC ${sbs_sim_box2d_sources} $<TARGET_OBJECTS:sbs_sim_common>)
target_include_directories(sbs_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbs_sim PUBLIC sbs_runtime tomlplusplus::tomlplusplus fmt::fmt)
# Box2D (cmake/box2d.cmake) is the simulator's own: no header that others include names it.
target_link_libraries(sbs_sim PRIVATE sbs_box2d)
# The robot models the search for data falls back on (data_dir.hpp): robots/*.toml compiled in.
sbs_embed(sbs_sim_common khepera_toml ${PROJECT_SOURCE_DIR}/robots/khepera.toml)
sbs_embed(sbs_sim_common e_puck_toml ${PROJECT_SOURCE_DIR}/robots/e-puck.toml)
# The clone and the prefix that search knows, in one small file (data_dir_paths.cpp).
include(GNUInstallDirs)
set_source_files_properties(data_dir_paths.cpp PROPERTIES COMPILE_DEFINITIONS
  "SBS_CLONE_DIR=\"${PROJECT_SOURCE_DIR}\";SBS_INSTALL_DATADIR=\"${CMAKE_INSTALL_FULL_DATADIR}/sbs\"")

# The same simulator on the reference Box2D (without the patches that only save work), for
# the tests that a run is the same on both.
add_library(sbs_sim_reference STATIC EXCLUDE_FROM_ALL ${sbs_sim_box2d_sources} $<TARGET_OBJECTS:sbs_sim_common>)
target_include_directories(sbs_sim_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbs_sim_reference PUBLIC sbs_runtime tomlplusplus::tomlplusplus fmt::fmt)
target_link_libraries(sbs_sim_reference PRIVATE sbs_box2d_reference)
