# Box2D 2.4.1 from Debian's source package (box2d 2.4.1-3, fetched by script/fetch-box2d into a
# cache outside the tree), with this project's patches (third_party/box2d/patches, in order),
# built as static libraries with hidden symbols that sbs_sim links privately:
#   sbs_box2d            every patch: what sbs runs;
#   sbs_box2d_reference  without the patches that only save work (for tests: a run must be
#                        the same with both).
# Each is extracted and patched in the build folder at configure time (the cache is only read).
set(SBS_BOX2D_VERSION 2.4.1-3)
# The .dsc that apt fetched (its checksums check the tarballs: dpkg-source -x).
set(SBS_BOX2D_DSC_SHA256 d9937a4737cc75489094d5dece12f44de3f880191ab56381899a47a1de9fad6d)
if(DEFINED ENV{SBS_BOX2D_CACHE})
  set(sbs_box2d_cache_default $ENV{SBS_BOX2D_CACHE})
elseif(DEFINED ENV{XDG_CACHE_HOME} AND NOT "$ENV{XDG_CACHE_HOME}" STREQUAL "")
  set(sbs_box2d_cache_default $ENV{XDG_CACHE_HOME}/sbs/box2d)
else()
  set(sbs_box2d_cache_default $ENV{HOME}/.cache/sbs/box2d)
endif()
set(SBS_BOX2D_CACHE ${sbs_box2d_cache_default} CACHE PATH "where script/fetch-box2d put Debian's box2d source package")

set(sbs_box2d_dsc ${SBS_BOX2D_CACHE}/box2d_${SBS_BOX2D_VERSION}.dsc)
if(NOT EXISTS ${sbs_box2d_dsc})
  message(FATAL_ERROR "Box2D's source (Debian's box2d ${SBS_BOX2D_VERSION}) is not in ${SBS_BOX2D_CACHE}: script/bootstrap fetches it")
endif()
file(SHA256 ${sbs_box2d_dsc} sbs_box2d_dsc_sha)
if(NOT sbs_box2d_dsc_sha STREQUAL SBS_BOX2D_DSC_SHA256)
  message(FATAL_ERROR "${sbs_box2d_dsc}: SHA-256 ${sbs_box2d_dsc_sha}, not Debian's ${SBS_BOX2D_DSC_SHA256}: delete ${SBS_BOX2D_CACHE} and run script/bootstrap")
endif()
find_program(SBS_DPKG_SOURCE dpkg-source)
find_program(SBS_PATCH patch)
if(NOT SBS_DPKG_SOURCE OR NOT SBS_PATCH)
  message(FATAL_ERROR "dpkg-source and patch are needed to unpack Box2D's source: script/bootstrap installs them")
endif()

file(GLOB sbs_box2d_patches CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/third_party/box2d/patches/*.patch)
list(SORT sbs_box2d_patches)
# The patches that only save work (the same numbers as without them): left out of the reference.
set(sbs_box2d_work_saving 0005-grid-pair-search.patch 0006-sincos-free-paths.patch 0007-wheel-short-solve.patch
                          0008-awake-only-solve.patch 0009-islands-on-threads.patch
                          0010-wheel-islands-together.patch 0011-islands-as-parts.patch
                          0012-wheel-pair-solve.patch 0013-stack-allocator-inline.patch)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${sbs_box2d_dsc} ${sbs_box2d_patches})

# sbs_box2d_unpack(DIR PATCH...): Debian's source with these patches in DIR (redone when any input changed).
function(sbs_box2d_unpack dir)
  set(key "${SBS_BOX2D_DSC_SHA256}")
  foreach(p ${ARGN})
    file(SHA256 ${p} h)
    string(APPEND key " ${h}")
  endforeach()
  if(EXISTS ${dir}/.sbs-key)
    file(READ ${dir}/.sbs-key old)
    if(old STREQUAL key)
      return()
    endif()
  endif()
  file(REMOVE_RECURSE ${dir})
  get_filename_component(parent ${dir} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  execute_process(COMMAND ${SBS_DPKG_SOURCE} --no-copy -x ${sbs_box2d_dsc} ${dir}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "dpkg-source -x ${sbs_box2d_dsc} failed (a damaged download? delete ${SBS_BOX2D_CACHE} and run script/bootstrap):\n${out}")
  endif()
  foreach(p ${ARGN})
    execute_process(COMMAND ${SBS_PATCH} -p1 --forward --batch --quiet -i ${p} WORKING_DIRECTORY ${dir}
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "${p} does not apply to Box2D ${SBS_BOX2D_VERSION}:\n${out}")
    endif()
  endforeach()
  file(WRITE ${dir}/.sbs-key "${key}")
endfunction()

# sbs_box2d_library(TARGET DIR): the static library from an unpacked tree. Our compiler and
# flags (the build type's), no warnings of our own; every symbol hidden, so nothing outside the
# library can replace or see one of its members.
function(sbs_box2d_library target dir)
  file(GLOB_RECURSE sources ${dir}/src/*.cpp)
  add_library(${target} STATIC ${sources})
  target_include_directories(${target} SYSTEM PUBLIC ${dir}/include)
  target_include_directories(${target} PRIVATE ${dir}/src)
  target_compile_options(${target} PRIVATE -w)
  set_target_properties(${target} PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                                             POSITION_INDEPENDENT_CODE ON)
endfunction()

set(sbs_box2d_reference_patches)
foreach(p ${sbs_box2d_patches})
  get_filename_component(name ${p} NAME)
  if(NOT name IN_LIST sbs_box2d_work_saving)
    list(APPEND sbs_box2d_reference_patches ${p})
  endif()
endforeach()
sbs_box2d_unpack(${PROJECT_BINARY_DIR}/box2d/patched ${sbs_box2d_patches})
sbs_box2d_unpack(${PROJECT_BINARY_DIR}/box2d/reference ${sbs_box2d_reference_patches})
sbs_box2d_library(sbs_box2d ${PROJECT_BINARY_DIR}/box2d/patched)
sbs_box2d_library(sbs_box2d_reference ${PROJECT_BINARY_DIR}/box2d/reference)
