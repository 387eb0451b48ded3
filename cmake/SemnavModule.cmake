# semnav_module(<folder> LAYER <layer> SOURCES ... [DEPS ...] [EXTERNAL ...])
#
# Declares the library of one source folder (target semnav_<folder with / -> _>), with an
# explicit link list. DEPS are other semnav folders; EXTERNAL are third-party targets. The
# layer table of ARCHITECTURE.md section 2 is checked here, so a forbidden include-and-link
# (say nav -> sim) fails at configure time rather than in review.

set(SEMNAV_LAYER_ALLOWED_core "")
set(SEMNAV_LAYER_ALLOWED_scenes "core")
set(SEMNAV_LAYER_ALLOWED_sim "core;scenes;sim")
set(SEMNAV_LAYER_ALLOWED_nav "core;nav")
set(SEMNAV_LAYER_ALLOWED_eval "core;scenes;sim;nav;eval")

set(SEMNAV_EXTERNAL_ALLOWED_core "Eigen3::Eigen;yaml-cpp;semnav_dep_random123")
set(SEMNAV_EXTERNAL_ALLOWED_scenes "TinyGLTF::TinyGLTF;OpenImageIO::OpenImageIO;semnav_dep_libdeflate")
set(SEMNAV_EXTERNAL_ALLOWED_sim
    "embree;TBB::tbb;semnav_dep_geographiclib;OpenImageIO::OpenImageIO;TinyGLTF::TinyGLTF;nlohmann_json::nlohmann_json")
set(SEMNAV_EXTERNAL_ALLOWED_nav
    "semnav_dep_opencv;Ceres::ceres;semnav_dep_geographiclib;SQLite::SQLite3;TBB::tbb")
set(SEMNAV_EXTERNAL_ALLOWED_eval "*")

function(semnav_target_name folder out)
  string(REPLACE "/" "_" name "${folder}")
  set(${out} "semnav_${name}" PARENT_SCOPE)
endfunction()

function(semnav_module folder)
  cmake_parse_arguments(ARG "" "LAYER" "SOURCES;DEPS;EXTERNAL" ${ARGN})
  if(NOT DEFINED SEMNAV_LAYER_ALLOWED_${ARG_LAYER})
    message(FATAL_ERROR "semnav_module(${folder}): unknown layer '${ARG_LAYER}'")
  endif()
  semnav_target_name(${folder} target)
  add_library(${target} STATIC ${ARG_SOURCES})
  semnav_use_pch(${target})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/internal)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/internal)
  endif()
  set_property(TARGET ${target} PROPERTY SEMNAV_LAYER ${ARG_LAYER})

  foreach(dep IN LISTS ARG_DEPS)
    semnav_target_name(${dep} dep_target)
    if(NOT TARGET ${dep_target})
      message(FATAL_ERROR "semnav_module(${folder}): '${dep}' is not declared yet")
    endif()
    get_property(dep_layer TARGET ${dep_target} PROPERTY SEMNAV_LAYER)
    if(NOT dep_layer IN_LIST SEMNAV_LAYER_ALLOWED_${ARG_LAYER})
      message(FATAL_ERROR
        "layer rule: ${folder} (${ARG_LAYER}) may not depend on ${dep} (${dep_layer})")
    endif()
    target_link_libraries(${target} PUBLIC ${dep_target})
  endforeach()

  foreach(ext IN LISTS ARG_EXTERNAL)
    if(NOT "${SEMNAV_EXTERNAL_ALLOWED_${ARG_LAYER}}" STREQUAL "*" AND
       NOT ext IN_LIST SEMNAV_EXTERNAL_ALLOWED_${ARG_LAYER})
      message(FATAL_ERROR "layer rule: ${folder} (${ARG_LAYER}) may not link ${ext}")
    endif()
    target_link_libraries(${target} PUBLIC ${ext})
  endforeach()
endfunction()

# semnav_test(<folder> SOURCES ... [DEPS ...] [EXTERNAL_DATA <path>]): one Catch2 binary per
# module, registered with ctest under the module's folder name ("nav/core"), so `ctest -R nav/`
# selects a layer.
#
# EXTERNAL_DATA marks tests whose data is not in the repository (<path> relative to the source
# tree, e.g. ../shared/gltf): the binary's main (test/support/external_data_main.cpp) exits
# with 77 when that folder is absent, naming the tests it skips, and ctest reports the entry
# as skipped; SEMNAV_REQUIRE_EXTERNAL=1 (CI) makes the absence a failure. Such entries carry
# the ctest label "external" (`ctest -L external`, `ctest -LE external`).
function(semnav_test folder)
  cmake_parse_arguments(ARG "" "EXTERNAL_DATA" "SOURCES;DEPS" ${ARGN})
  string(REPLACE "/" "_" name "${folder}")
  if(ARG_EXTERNAL_DATA)
    add_executable(test_${name} ${ARG_SOURCES} ${PROJECT_SOURCE_DIR}/test/support/external_data_main.cpp)
    # It defines CATCH_CONFIG_RUNNER before Catch2, which the precompiled Catch2 would not see.
    set_source_files_properties(${PROJECT_SOURCE_DIR}/test/support/external_data_main.cpp
                                PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
    target_compile_definitions(test_${name} PRIVATE SEMNAV_EXTERNAL_DATA="${ARG_EXTERNAL_DATA}")
  else()
    add_executable(test_${name} ${ARG_SOURCES})
    target_link_libraries(test_${name} PRIVATE semnav_test_main)
  endif()
  target_link_libraries(test_${name} PRIVATE semnav_test_support)
  semnav_use_pch(test_${name} TEST)
  foreach(dep IN LISTS ARG_DEPS)
    semnav_target_name(${dep} dep_target)
    target_link_libraries(test_${name} PRIVATE ${dep_target})
  endforeach()
  add_test(NAME ${folder} COMMAND test_${name})
  set_tests_properties(${folder} PROPERTIES
    ENVIRONMENT "SEMNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR};SEMNAV_BINARY_DIR=${PROJECT_BINARY_DIR}")
  if(ARG_EXTERNAL_DATA)
    set_tests_properties(${folder} PROPERTIES SKIP_RETURN_CODE 77)
    set_property(TEST ${folder} APPEND PROPERTY LABELS external)
  endif()
  if(folder IN_LIST SEMNAV_SANITIZE_SUBSET)  # test/CMakeLists.txt
    set_property(TEST ${folder} APPEND PROPERTY LABELS sanitize)
    add_dependencies(sanitize_subset test_${name})
  endif()
endfunction()
