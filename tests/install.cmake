# The installed tool and library: cmake --install into a scratch prefix, then from / the
# installed sbs with its shipped files, the man pages, the completions, and examples/embed
# built against the installed package (find_package(sbs)), run and hot-reloaded.
add_test(NAME install_prefix COMMAND ${PROJECT_SOURCE_DIR}/script/install-test ${PROJECT_BINARY_DIR})
set_tests_properties(install_prefix PROPERTIES LABELS install TIMEOUT 600)

# The .deb (script/package) unpacked into a bare root of the packages it declares (Depends,
# Recommends, their dependencies, the Essential shell tools) and used there by chroot from /:
# sbs check, sbs experiment --trials 2, examples/embed against /usr/lib/cmake/sbs, import sbs;
# the files stripped, their debug information in the -dbgsym package (script/deb-test).
add_test(NAME install_deb_bare_root COMMAND ${PROJECT_SOURCE_DIR}/script/deb-test ${PROJECT_BINARY_DIR})
set_tests_properties(install_deb_bare_root PROPERTIES LABELS install TIMEOUT 900)

# The one search for data by name (sim/data_dir.*): the library, and copies of sbs outside the clone.
sbs_add_test(install_data_dir_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/install_data_dir_test.cpp LIBS sbs_sim TIMEOUT 300)
add_dependencies(install_data_dir_test sbs)
