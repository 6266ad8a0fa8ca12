# sbs_lsp: the language server (docs/lsp.md): JSON-RPC framing, the dispatcher, the document store
# and the handlers. Every analysis is lang/'s; this library only speaks the protocol.
file(GLOB sbs_lsp_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sbs_lsp STATIC ${sbs_lsp_sources})
target_include_directories(sbs_lsp PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbs_lsp PUBLIC sbs_lang nlohmann_json::nlohmann_json PRIVATE Threads::Threads)
