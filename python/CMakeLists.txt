# The Python module `sbs` (docs/python.md): python/sbs/ (the API, Python) over sbs._core (this
# C++ extension, pybind11) on the same libraries the `sbs` command uses. Built when Debian's
# pybind11-dev and a python3 with its headers are found; the rest of the project never needs it.
# Debian's interpreter, not another one first on PATH: the module is for /usr/bin/python3.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "sbs: no pybind11 or python3 headers (pybind11-dev): the Python module is not built")
  return()
endif()

# A static library goes into the shared extension only as position-independent code; the
# executable is as fast as before (no interposition between the libraries' own functions).
foreach(lib sbs_lang sbs_runtime sbs_sim sbs_sim_common sbs_lab sbs_view sbs_box2d)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
endforeach()

# The build tree's package: build/python/sbs/ (the .py files and the extension), found with
# PYTHONPATH=build/python (the tests).
set(sbs_python_dir ${PROJECT_BINARY_DIR}/python/sbs)
pybind11_add_module(sbs_python MODULE NO_EXTRAS  # no LTO: the libraries are not LTO objects
  core_module.cpp core_diagnostics.cpp core_rules.cpp core_run.cpp core_batch.cpp interruptible.cpp
  # the command's helpers the module shares: the run's summary, shipped models, scenario names, check
  ${PROJECT_SOURCE_DIR}/cli/run_summary.cpp ${PROJECT_SOURCE_DIR}/cli/model_option.cpp
  ${PROJECT_SOURCE_DIR}/cli/files.cpp ${PROJECT_SOURCE_DIR}/cli/overwrite_guard.cpp ${PROJECT_SOURCE_DIR}/cli/check_file.cpp)
target_include_directories(sbs_python PRIVATE ${PROJECT_SOURCE_DIR}/cli)
# 8 files to a translation unit: pybind11's code (header-only) compiled once a batch, not once a file.
set_target_properties(sbs_python PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
target_link_libraries(sbs_python PRIVATE sbs_lang sbs_runtime sbs_sim sbs_lab sbs_view CLI11::CLI11 fmt::fmt
                                         nlohmann_json::nlohmann_json Threads::Threads)
# The libraries' symbols stay inside the extension: nothing clashes with another module's.
target_link_options(sbs_python PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(sbs_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${sbs_python_dir}
                      CXX_VISIBILITY_PRESET hidden)
file(GLOB sbs_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sbs/*.py)
set(sbs_python_copies)
foreach(py ${sbs_python_sources})
  get_filename_component(name ${py} NAME)
  add_custom_command(OUTPUT ${sbs_python_dir}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${py} ${sbs_python_dir}/${name}
                     DEPENDS ${py} COMMENT "")
  list(APPEND sbs_python_copies ${sbs_python_dir}/${name})
endforeach()
add_custom_target(sbs_python_files ALL DEPENDS ${sbs_python_copies})
add_dependencies(sbs_python sbs_python_files)

# Installed where the prefix's python3 looks: Debian's /usr/lib/python3/dist-packages for /usr
# (the .deb), PREFIX/lib/python3.X/dist-packages for another prefix (/usr/local: on sys.path).
# Decided at install time, as the prefix is (cmake --install --prefix, CPack's /usr).
set(sbs_py_version ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR})
install(CODE "
  if(CMAKE_INSTALL_PREFIX STREQUAL \"/usr\")
    set(sbs_py_dest \"\${CMAKE_INSTALL_PREFIX}/lib/python3/dist-packages/sbs\")
  else()
    set(sbs_py_dest \"\${CMAKE_INSTALL_PREFIX}/lib/python${sbs_py_version}/dist-packages/sbs\")
  endif()
  file(INSTALL DESTINATION \"\${sbs_py_dest}\" TYPE FILE FILES ${sbs_python_sources})
  file(INSTALL DESTINATION \"\${sbs_py_dest}\" TYPE MODULE FILES \"$<TARGET_FILE:sbs_python>\")
  if(CMAKE_INSTALL_DO_STRIP)  # cmake --install --strip (the .deb strips it when splitting the debug information)
    execute_process(COMMAND \"${CMAKE_STRIP}\" \"\$ENV{DESTDIR}\${sbs_py_dest}/$<TARGET_FILE_NAME:sbs_python>\")
  endif()
")
set(SBS_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)  # the tests' interpreter (tests/python.cmake)
# The .deb's python3 (cmake/install.cmake): the minor version the extension was built for.
math(EXPR sbs_py_next "${Python3_VERSION_MINOR} + 1")
set(SBS_PYTHON_VERSION ${sbs_py_version} PARENT_SCOPE)
set(SBS_PYTHON_NEXT_VERSION ${Python3_VERSION_MAJOR}.${sbs_py_next} PARENT_SCOPE)
