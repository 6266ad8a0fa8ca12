# Installation: the `sbs` tool with its data (share/sbs/rules, share/sbs/scenarios, share/sbs/robots), docs, man
# pages and shell completions; the libraries sbs::lang and sbs::runtime with headers free of
# Box2D, PEGTL and serial types and a versioned CMake package (find_package(sbs)); a .deb by CPack.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SBS_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/sbs)  # also known to sbs: sim/CMakeLists.txt

# Man pages and completions come from the app's own help texts (cli/docgen.cpp), at build time.
set(sbs_gen ${PROJECT_BINARY_DIR}/generated)
file(GLOB sbs_cli_help_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cli/*.cpp)
add_custom_command(
  OUTPUT ${sbs_gen}/man/man1/sbs.1.gz ${sbs_gen}/man/man5/sbs.5.gz ${sbs_gen}/sbs.bash ${sbs_gen}/_sbs
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${sbs_gen}/man
  COMMAND sbs generate-docs --man-dir ${sbs_gen}/man --language ${PROJECT_SOURCE_DIR}/docs/language.md
          --bash ${sbs_gen}/sbs.bash --zsh ${sbs_gen}/_sbs --version-text ${PROJECT_VERSION}
          --data-dir ${CMAKE_INSTALL_FULL_DATADIR}/sbs --doc-dir ${CMAKE_INSTALL_FULL_DOCDIR}  # the places the pages name
  COMMAND gzip -9nf ${sbs_gen}/man/man1/*.1 ${sbs_gen}/man/man5/sbs.5  # Debian ships pages gzipped
  DEPENDS sbs ${PROJECT_SOURCE_DIR}/docs/language.md
  COMMENT "man pages and completions from sbs's help texts")
add_custom_target(sbs_docs ALL DEPENDS ${sbs_gen}/man/man1/sbs.1.gz ${sbs_gen}/_sbs)

install(TARGETS sbs RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/rules/ DESTINATION ${SBS_INSTALL_DATADIR}/rules
        FILES_MATCHING PATTERN "*.sbs" PATTERN "README.md")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/sim/scenarios/ DESTINATION ${SBS_INSTALL_DATADIR}/scenarios
        FILES_MATCHING PATTERN "*.toml")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/robots/ DESTINATION ${SBS_INSTALL_DATADIR}/robots
        FILES_MATCHING PATTERN "*.toml")
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${sbs_gen}/man/ DESTINATION ${CMAKE_INSTALL_MANDIR})
install(FILES ${sbs_gen}/sbs.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME sbs)
install(FILES ${sbs_gen}/_sbs DESTINATION ${CMAKE_INSTALL_DATADIR}/zsh/vendor-completions)

# The libraries. Installed headers: lang/ and runtime/ minus the grammar (PEGTL's rules) and
# the TOML reader (toml++).
install(TARGETS sbs_lang sbs_runtime EXPORT sbs_targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
file(GLOB sbs_lang_headers ${PROJECT_SOURCE_DIR}/lang/*.hpp)
list(FILTER sbs_lang_headers EXCLUDE REGEX "/grammar[^/]*\\.hpp$")
file(GLOB sbs_runtime_headers ${PROJECT_SOURCE_DIR}/runtime/*.hpp)
list(FILTER sbs_runtime_headers EXCLUDE REGEX "/toml_reader\\.hpp$")  # the project's own: includes toml++
install(FILES ${sbs_lang_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sbs/lang)
install(FILES ${sbs_runtime_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sbs/runtime)
set_target_properties(sbs_lang PROPERTIES EXPORT_NAME lang)
set_target_properties(sbs_runtime PROPERTIES EXPORT_NAME runtime)
set(SBS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/sbs)
install(EXPORT sbs_targets NAMESPACE sbs:: DESTINATION ${SBS_CMAKE_DIR} FILE sbsTargets.cmake)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/sbsConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/sbsConfig.cmake INSTALL_DESTINATION ${SBS_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/sbsConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/sbsConfig.cmake ${PROJECT_BINARY_DIR}/sbsConfigVersion.cmake
        DESTINATION ${SBS_CMAKE_DIR})

# The .deb (script/package): runtime libraries found by dpkg-shlibdeps; the library's users
# also need the headers' and the static libraries' own dependencies.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME sbs)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "sbs maintainers <sbs@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "situated behavior sets: a rule language, tools and runtime for multirobot box-pushing")
set(CPACK_PACKAGE_DESCRIPTION
    "After Yamada and Saito (2001): write .sbs rule files, check and lint them, run them on a\nsimulator or a Khepera, run the paper's experiments; the C++ libraries sbs::lang and\nsbs::runtime embed the language in a robot controller (find_package(sbs)).")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libfmt-dev, nlohmann-json3-dev, libtomlplusplus-dev, cmake, g++, make")
if(TARGET sbs_python)  # the Python module (python/): Debian's python3 of the build, numpy
  set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "${CPACK_DEBIAN_PACKAGE_RECOMMENDS}, python3 (>= ${SBS_PYTHON_VERSION}), python3 (<< ${SBS_PYTHON_NEXT_VERSION}), python3-numpy")
endif()
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://example.invalid/sbs")
# As distributions package: the installed files carry no debug information; the executable's
# and the Python module's go to sbs-dbgsym_VERSION_ARCH.ddeb as /usr/lib/debug/.build-id/NN/REST.debug
# (gdb finds them by the build-id), the static libraries' are dropped as dh_strip drops them.
set(CPACK_STRIP_FILES OFF)  # the dbgsym split strips, after copying the debug information out
set(CPACK_DEBIAN_DEBUGINFO_PACKAGE ON)
set(CPACK_PRE_BUILD_SCRIPTS ${PROJECT_SOURCE_DIR}/cmake/strip_static_libraries.cmake)
install(CODE "if(CMAKE_INSTALL_DO_STRIP)  # cmake --install --strip: the static libraries too
  set(DIR \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}\")
  include(\"${PROJECT_SOURCE_DIR}/cmake/strip_static_libraries.cmake\")
endif()")
include(CPack)
