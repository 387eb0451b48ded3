# Two precompiled headers, each built once by an object library of one empty source and
# reused by the targets (target_precompile_headers REUSE_FROM):
# - semnav_pch: the standard headers most sources include and Eigen (allowed in every layer,
#   so that the layer rules of SemnavModule.cmake still see every other include);
# - semnav_pch_test: the same and Catch2, for the test binaries.
# All targets share the global compile options; include directories and the ceres/glog
# definitions some add do not touch these headers. GCC checks a precompiled header against
# each use and falls back to the text (-Winvalid-pch says so) when it does not match.
# The measured saving is in docs/performance.md ("Build time").
set(SEMNAV_PCH_HEADERS
  <algorithm> <array> <chrono> <cmath> <cstdint> <cstdio> <filesystem> <fstream> <functional>
  <iostream> <limits> <map> <memory> <optional> <set> <span> <sstream> <string> <string_view>
  <utility> <vector>
  <Eigen/Core> <Eigen/Geometry>)

if(SEMNAV_PCH)
  file(WRITE ${PROJECT_BINARY_DIR}/pch_anchor.cpp "// the translation unit of the precompiled headers\n")
  add_library(semnav_pch OBJECT ${PROJECT_BINARY_DIR}/pch_anchor.cpp)
  target_link_libraries(semnav_pch PRIVATE Eigen3::Eigen)
  target_precompile_headers(semnav_pch PRIVATE ${SEMNAV_PCH_HEADERS})
  add_library(semnav_pch_test OBJECT ${PROJECT_BINARY_DIR}/pch_anchor.cpp)
  target_link_libraries(semnav_pch_test PRIVATE Eigen3::Eigen Catch2::Catch2)
  target_precompile_headers(semnav_pch_test PRIVATE ${SEMNAV_PCH_HEADERS} <catch2/catch.hpp>)
endif()

# semnav_use_pch(<target> [TEST]): `target` reuses semnav_pch (semnav_pch_test with TEST).
function(semnav_use_pch target)
  if(NOT SEMNAV_PCH)
    return()
  endif()
  cmake_parse_arguments(ARG "TEST" "" "" ${ARGN})
  if(ARG_TEST)
    target_precompile_headers(${target} REUSE_FROM semnav_pch_test)
  else()
    target_precompile_headers(${target} REUSE_FROM semnav_pch)
  endif()
endfunction()
