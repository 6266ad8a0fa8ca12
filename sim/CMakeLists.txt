# sbs_sim: the Box2D arena and simulated Kheperas; scenarios (TOML).
file(GLOB sbs_sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(sbs_sim_sources)
  add_library(sbs_sim STATIC ${sbs_sim_sources})
  set(scope PUBLIC)
else()  # a stage not written yet: headers only
  add_library(sbs_sim INTERFACE)
  set(scope INTERFACE)
endif()
target_include_directories(sbs_sim ${scope} ${PROJECT_SOURCE_DIR})
target_link_libraries(sbs_sim ${scope} sbs_runtime tomlplusplus::tomlplusplus fmt::fmt)
# Box2D (cmake/box2d.cmake) is the simulator's own: no header that others include names it.
target_link_libraries(sbs_sim PRIVATE sbs_box2d)

# The same simulator on the reference Box2D (without the patches that only save work), for
# the tests that a run is the same on both.
add_library(sbs_sim_reference STATIC EXCLUDE_FROM_ALL ${sbs_sim_sources})
target_include_directories(sbs_sim_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbs_sim_reference PUBLIC sbs_runtime tomlplusplus::tomlplusplus fmt::fmt)
target_link_libraries(sbs_sim_reference PRIVATE sbs_box2d_reference)
