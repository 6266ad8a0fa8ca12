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
target_link_libraries(sbs_sim ${scope} sbs_runtime box2d::box2d tomlplusplus::tomlplusplus fmt::fmt)
