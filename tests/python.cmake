# The Python module (python/, docs/python.md) with pytest, on the interpreter it was built for
# (Debian's python3): its runs, diagnostics, tables and batches equal the `sbs` command's; its
# errors and Ctrl-C (tests/python_test.py); docs/python.md's example script runs and plots.
if(TARGET sbs_python)
  set(sbs_python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "SBS_EXE=$<TARGET_FILE:sbs>"
                     "SBS_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "MPLBACKEND=Agg")
  add_test(NAME python_test
           COMMAND ${SBS_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_LIST_DIR}/python_test.py
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  add_test(NAME python_doc_example
           COMMAND ${SBS_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_LIST_DIR}/python_doc_test.py
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(python_test python_doc_example PROPERTIES ENVIRONMENT "${sbs_python_env}" TIMEOUT 600)
endif()
