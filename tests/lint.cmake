# lint, fmt, diff: the exact analyses against brute force, the commands on real files, and
# the budget (issue 14: variable order, node budget, sampled estimates).
sbs_add_test(lint_engine_test SOURCES lint_engine_test.cpp LIBS sbs_lang TIMEOUT 120)
sbs_add_test(lint_report_test SOURCES lint_report_test.cpp LIBS sbs_lang)
sbs_add_test(lint_files_test SOURCES lint_files_test.cpp LIBS sbs_lang)
sbs_add_test(fmt_test SOURCES fmt_test.cpp LIBS sbs_lang)
sbs_add_test(diff_test SOURCES diff_test.cpp LIBS sbs_lang)
sbs_add_test(lint_budget_test SOURCES lint_budget_test.cpp LIBS sbs_lang TIMEOUT 300)
# Flapping from runs' traces (sbs lint --runs): must fire, must not.
sbs_add_test(lint_flapping_test SOURCES lint_flapping_test.cpp LIBS sbs_lang nlohmann_json::nlohmann_json TIMEOUT 120)
add_dependencies(lint_flapping_test sbs)
