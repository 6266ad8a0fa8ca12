# lint, fmt, diff: the exact analyses against brute force, and the commands on real files.
sbs_add_test(lint_engine_test SOURCES lint_engine_test.cpp LIBS sbs_lang TIMEOUT 120)
