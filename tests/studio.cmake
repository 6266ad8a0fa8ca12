# The studio's suites (studio/): every endpoint through an HTTP client, streams, hot reload;
# and the page and the static replay in a real browser (headless Chromium via Selenium).
sbs_add_test(studio_server_test SOURCES studio_server_test.cpp LIBS sbs_studio TIMEOUT 300)
sbs_add_test(studio_guard_test SOURCES studio_guard_test.cpp LIBS sbs_studio TIMEOUT 300)
sbs_add_test(studio_reload_test SOURCES studio_reload_test.cpp LIBS sbs_studio TIMEOUT 300)

find_program(SBS_CHROMEDRIVER chromedriver)
# Debian's python3, where python3-selenium is (not a pyenv or venv earlier on PATH).
find_program(SBS_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SBS_CHROMEDRIVER AND SBS_SYSTEM_PYTHON3)
  add_test(NAME studio_browser_test
           COMMAND ${SBS_SYSTEM_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/studio_browser_test.py
                   --sbs $<TARGET_FILE:sbs> --source ${PROJECT_SOURCE_DIR} --out ${PROJECT_BINARY_DIR}
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(studio_browser_test PROPERTIES TIMEOUT 300)
else()
  message(WARNING "chromium-driver or python3 missing: studio_browser_test is not registered (script/bootstrap --test installs them)")
endif()
add_dependencies(studio_guard_test sbs)
add_dependencies(studio_reload_test sbs)
