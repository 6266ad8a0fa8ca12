# The `sbs` command: one file per subcommand, wiring only. Each file registers itself.
file(GLOB sbs_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(sbs ${sbs_cli_sources})
target_link_libraries(sbs PRIVATE sbs_lang sbs_runtime sbs_sim sbs_lab sbs_view sbs_robot sbs_lsp sbs_studio CLI11::CLI11 fmt::fmt
                                  nlohmann_json::nlohmann_json)
set_target_properties(sbs PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
