# The language's suites: one per component (grammar, parser, checker, table, diagnostics,
# robustness, golden files, CLI). Together they take a few seconds.
sbs_add_test(lang_reference_test SOURCES lang_reference_test.cpp LIBS sbs_lang)
sbs_add_test(lang_grammar_test SOURCES lang_grammar_test.cpp LIBS sbs_lang)
sbs_add_test(lang_parser_test SOURCES lang_parser_test.cpp LIBS sbs_lang)
sbs_add_test(lang_checker_test SOURCES lang_checker_test.cpp LIBS sbs_lang)
sbs_add_test(lang_table_test SOURCES lang_table_test.cpp LIBS sbs_lang TIMEOUT 120)
sbs_add_test(lang_diagnostics_test SOURCES lang_diagnostics_test.cpp LIBS sbs_lang)
sbs_add_test(lang_robustness_test SOURCES lang_robustness_test.cpp LIBS sbs_lang TIMEOUT 120)
sbs_add_test(lang_golden_test SOURCES lang_golden_test.cpp LIBS sbs_lang)
sbs_add_test(lang_csv_test SOURCES lang_csv_test.cpp LIBS sbs_lang)
sbs_add_test(lang_cli_test SOURCES lang_cli_test.cpp LIBS sbs_lang nlohmann_json::nlohmann_json TIMEOUT 120)
add_dependencies(lang_cli_test sbs)
# --model on check, lint and table: thresholds in mm, speeds above a robot's top speed.
sbs_add_test(lang_model_cli_test SOURCES lang_model_cli_test.cpp LIBS sbs_lang nlohmann_json::nlohmann_json TIMEOUT 120)
add_dependencies(lang_model_cli_test sbs)
sbs_add_test(lang_situation_names_test SOURCES lang_situation_names_test.cpp LIBS sbs_lab TIMEOUT 120)
