# Strips the debug information from the static libraries under a folder, as Debian's dh_strip
# does for a -dev package (their symbols stay: programs still link against them). Run by CPack
# on its staging folder (CPACK_PRE_BUILD_SCRIPTS: CPACK_TEMPORARY_INSTALL_DIRECTORY) and by
# `cmake --install --strip` (cmake/install.cmake: DIR). The executable and the Python module
# keep theirs until CPack moves it into the -dbgsym package (CPACK_DEBIAN_DEBUGINFO_PACKAGE).
if(NOT DIR)
  set(DIR "${CPACK_TEMPORARY_INSTALL_DIRECTORY}")
endif()
file(GLOB_RECURSE archives "${DIR}/*.a")
foreach(a IN LISTS archives)
  execute_process(COMMAND strip --strip-debug "${a}" RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "strip --strip-debug ${a} failed")
  endif()
endforeach()
