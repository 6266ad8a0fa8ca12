# The language server: a whole session and the robustness cases over pipes (lsp_test), a real
# Neovim as the client (lsp_neovim), the TextMate grammar on the real engine (lsp_textmate).
sbs_add_test(lsp_test SOURCES lsp_test.cpp LIBS sbs_lang nlohmann_json::nlohmann_json Threads::Threads TIMEOUT 300)
add_dependencies(lsp_test sbs)

# The editors, as a person uses them. Both tools come from script/bootstrap --test (Debian's neovim;
# node with the npm packages of editors/vscode/package-lock.json); without them the tests fail
# and say so, they are never skipped.
find_program(SBS_NVIM nvim)
find_program(SBS_NODE node)
if(SBS_NVIM)
  add_test(NAME lsp_neovim COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lsp_neovim_test.sh
           ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
else()
  add_test(NAME lsp_neovim COMMAND sh -c "echo 'nvim not found: run script/bootstrap --test'; exit 1")
endif()
set_tests_properties(lsp_neovim PROPERTIES TIMEOUT 240)
if(SBS_NODE)
  add_test(NAME lsp_textmate COMMAND ${SBS_NODE} ${PROJECT_SOURCE_DIR}/editors/vscode/test/grammar.test.js
           ${PROJECT_SOURCE_DIR}/rules/yamada-saito.sbs)
else()
  add_test(NAME lsp_textmate COMMAND sh -c "echo 'node not found: run script/bootstrap --test'; exit 1")
endif()
set_tests_properties(lsp_textmate PROPERTIES TIMEOUT 120)
sbs_add_test(lsp_lang_test SOURCES lsp_lang_test.cpp LIBS sbs_lang)
if(SBS_NODE)
  add_test(NAME lsp_vscode_package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lsp_vscode_package_test.sh
           ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
else()
  add_test(NAME lsp_vscode_package COMMAND sh -c "echo 'node not found: run script/bootstrap --test'; exit 1")
endif()
set_tests_properties(lsp_vscode_package PROPERTIES TIMEOUT 180)
# Both read editors/vscode/node_modules, which script/bootstrap --test fills (`npm ci`); a checkout that
# skipped it gets them from this setup first, so neither verdict depends on which test ran first.
add_test(NAME editors_vscode_npm_ci
         COMMAND sh -c "test -d node_modules/vscode-textmate -a -d node_modules/@vscode/vsce || npm ci --no-audit --no-fund --loglevel=error"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/editors/vscode)
set_tests_properties(editors_vscode_npm_ci PROPERTIES FIXTURES_SETUP editors_vscode_node_modules TIMEOUT 300)
set_tests_properties(lsp_textmate lsp_vscode_package PROPERTIES FIXTURES_REQUIRED editors_vscode_node_modules
                     RESOURCE_LOCK editors_vscode_node_modules)
sbs_add_test(lsp_diagnostics_test SOURCES lsp_diagnostics_test.cpp LIBS sbs_lsp)
