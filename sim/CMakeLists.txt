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
# The robot models the search for data falls back on (data_dir.hpp): robots/*.toml compiled in.
sbs_embed(sbs_sim khepera_toml ${PROJECT_SOURCE_DIR}/robots/khepera.toml)
sbs_embed(sbs_sim e_puck_toml ${PROJECT_SOURCE_DIR}/robots/e-puck.toml)
# The clone and the prefix that search knows, in one small file (data_dir_paths.cpp).
include(GNUInstallDirs)
set_source_files_properties(data_dir_paths.cpp PROPERTIES COMPILE_DEFINITIONS
  "SBS_CLONE_DIR=\"${PROJECT_SOURCE_DIR}\";SBS_INSTALL_DATADIR=\"${CMAKE_INSTALL_FULL_DATADIR}/sbs\"")

# The same simulator on the reference Box2D (without the patches that only save work), for
# the tests that a run is the same on both.
add_library(sbs_sim_reference STATIC EXCLUDE_FROM_ALL ${sbs_sim_sources}
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_khepera_toml.cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_e_puck_toml.cpp)
target_include_directories(sbs_sim_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbs_sim_reference PUBLIC sbs_runtime tomlplusplus::tomlplusplus fmt::fmt)
target_link_libraries(sbs_sim_reference PRIVATE sbs_box2d_reference)
