# sbs_runtime: robot interface, robot model files (TOML), recognizer, decision, actions, trace.
# Knows no Box2D, no serial port.
file(GLOB sbs_runtime_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(sbs_runtime_sources)
  add_library(sbs_runtime STATIC ${sbs_runtime_sources})
  set(scope PUBLIC)
else()  # a stage not written yet: headers only
  add_library(sbs_runtime INTERFACE)
  set(scope INTERFACE)
endif()
target_include_directories(sbs_runtime ${scope} $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                               $<INSTALL_INTERFACE:include/sbs>)
target_link_libraries(sbs_runtime ${scope} sbs_lang fmt::fmt)
# toml_reader.cpp reads TOML (the robot model files here, scenarios in sim/); no installed
# header includes toml++ (cmake/install.cmake leaves toml_reader.hpp out).
if(sbs_runtime_sources)
  target_link_libraries(sbs_runtime PRIVATE tomlplusplus::tomlplusplus)
endif()
