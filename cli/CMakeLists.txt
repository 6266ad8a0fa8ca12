# The `sbs` command: one file per subcommand, wiring only. Each file registers itself.
file(GLOB sbs_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(sbs ${sbs_cli_sources})
target_link_libraries(sbs PRIVATE sbs_lang sbs_runtime sbs_sim sbs_lab sbs_view sbs_robot sbs_lsp sbs_studio CLI11::CLI11 fmt::fmt
                                  nlohmann_json::nlohmann_json)
set_target_properties(sbs PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# Compiled 8 files to a translation unit: each file's CLI11 (header-only) and JSON code is then
# compiled once a batch instead of once a file, most of the command's compile time.
set_target_properties(sbs PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
# The commit for `sbs --version`, looked up at every build; the tiny file it writes changes
# only with the commit (cmake/build_commit.cmake), so nothing else is rebuilt for it.
set(sbs_build_commit_cpp ${PROJECT_BINARY_DIR}/generated/sbs_build_commit.cpp)
add_custom_target(sbs_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${sbs_build_commit_cpp}
          -P ${PROJECT_SOURCE_DIR}/cmake/build_commit.cmake
  BYPRODUCTS ${sbs_build_commit_cpp}
  COMMENT "" VERBATIM)
target_sources(sbs PRIVATE ${sbs_build_commit_cpp})
target_include_directories(sbs PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(sbs sbs_build_commit)
