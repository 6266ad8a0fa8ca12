# The docs as a user reads them: the repository stands alone (no reference to files outside
# it) and every link names a file that exists. Their examples run in cli_doc_test (cli.cmake).
sbs_add_test(docs_links_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/docs_links_test.cpp TIMEOUT 60)
