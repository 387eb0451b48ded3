# One Catch2 binary per module, registered with ctest under the module's folder name; each
# module's tests are declared in test/<module>/CMakeLists.txt.
# The Catch2 main is a library of its own so that binaries of external data
# (semnav_test(... EXTERNAL_DATA ...)) can use support/external_data_main.cpp instead.
add_library(semnav_test_support STATIC support/process.cpp)
target_include_directories(semnav_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(semnav_test_support PUBLIC Catch2::Catch2 Eigen3::Eigen)
add_library(semnav_test_main STATIC support/catch_main.cpp)
target_link_libraries(semnav_test_main PUBLIC Catch2::Catch2)

# The sanitizer subset (`scripts/test --sanitize --subset`, which CI runs): the tests of the
# modules that parse outside input (CSV, YAML, glTF, PNG, drive folders) and own raw buffers
# (Embree geometry, images, label maps), none of which needs the semnav executable, so the
# sanitized build stays the libraries up to sim/. semnav_test() gives them the ctest label
# "sanitize" and makes target sanitize_subset depend on them.
set(SEMNAV_SANITIZE_SUBSET nav/core scenes/png sim/scene sim/scene/external sim/render
    sim/segmentation sim/sensors sim/drive)
add_custom_target(sanitize_subset)

foreach(module IN LISTS SEMNAV_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/scripts/CMakeLists.txt)
  add_subdirectory(scripts)
endif()
