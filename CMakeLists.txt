cmake_minimum_required(VERSION 3.25)
# RelWithDebInfo with line tables only (-g1): file:line in backtraces, perf and sanitizer
# reports, at about two thirds of the compile time of -g (eval_command.cpp: 21.4 s against
# 34.1 s CPU; -g0 20.7 s). Set before project() so that it is the cache's initial value; an
# existing build folder keeps its own.
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG" CACHE STRING "C++ flags of RelWithDebInfo")
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG" CACHE STRING "C flags of RelWithDebInfo")
project(semnav VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SEMNAV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SEMNAV_FUZZ "Build libFuzzer targets (needs clang)" OFF)
# Precompiled headers (cmake/PrecompiledHeaders.cmake): the standard library, Eigen and Catch2
# parsed once per build instead of once per translation unit. Off for the fuzz build, whose
# targets' flags differ.
option(SEMNAV_PCH "Precompile the common headers" ON)
if(SEMNAV_FUZZ)
  set(SEMNAV_PCH OFF)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # ccache caches a translation unit that uses a precompiled header only with this sloppiness
  # (ccache's manual, "Precompiled headers"); ccache 4.7 takes it from the environment only.
  set(launcher "${CCACHE_PROGRAM}")
  if(SEMNAV_PCH)
    set(launcher "${CMAKE_COMMAND};-E;env;CCACHE_SLOPPINESS=pch_defines,time_macros;${CCACHE_PROGRAM}")
  endif()
  set(CMAKE_CXX_COMPILER_LAUNCHER "${launcher}")
  set(CMAKE_C_COMPILER_LAUNCHER "${launcher}")
endif()

# Floating point must give the same bits everywhere: no contraction into FMA, no fast-math,
# no host-specific ISA.
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off -fno-fast-math)
if(SEMNAV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/Dependencies.cmake)
include(cmake/PrecompiledHeaders.cmake)
include(cmake/SemnavModule.cmake)
include(cmake/BuildInfo.cmake)

enable_testing()

# Layers, bottom to top (ARCHITECTURE.md section 2). Each add_subdirectory below declares its
# libraries with semnav_module(), which enforces the layer table.
# Module folders in dependency order; a folder is added when its CMakeLists.txt exists.
set(SEMNAV_MODULES
  nav/core
  scenes
  sim/scene sim/trajectory sim/render sim/sensors sim/segmentation sim/drive
  nav/semantic nav/tracking nav/estimation nav/odometry nav/mapping nav/localization
  eval/doctor eval/metrics eval/experiments eval/cli)
foreach(module IN LISTS SEMNAV_MODULES)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
add_subdirectory(test)
