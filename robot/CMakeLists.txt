# sbs_robot: serial port, Khepera protocol codec (pure), Khepera robot, pty emulator.
file(GLOB sbs_robot_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(sbs_robot_sources)
  add_library(sbs_robot STATIC ${sbs_robot_sources})
  set(scope PUBLIC)
else()  # a stage not written yet: headers only
  add_library(sbs_robot INTERFACE)
  set(scope INTERFACE)
endif()
target_include_directories(sbs_robot ${scope} ${PROJECT_SOURCE_DIR})
target_link_libraries(sbs_robot ${scope} sbs_runtime fmt::fmt Threads::Threads util)
