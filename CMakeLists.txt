cmake_minimum_required(VERSION 3.25)
# C is enabled on purpose: VTK's and PCL's CMake configs refer to MPI::MPI_C.
project(WildOccStudio VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(WILDOCC_BUILD_GUI "Build the Qt/VTK widgets and the studio" ON)
option(WILDOCC_BUILD_TESTS "Build the tests" ON)
# Sanitizers (WILDOCC_SANITIZE) and the libFuzzer harnesses (WILDOCC_BUILD_FUZZERS):
# see cmake/Sanitizers.cmake and docs/reliability.md.
include(${PROJECT_SOURCE_DIR}/cmake/Sanitizers.cmake)
include(${PROJECT_SOURCE_DIR}/cmake/Version.cmake)
include(GNUInstallDirs)

add_subdirectory(resources)
add_subdirectory(core)
if(WILDOCC_BUILD_GUI)
  add_subdirectory(widgets)
endif()
add_subdirectory(app)
add_subdirectory(packaging)
if(WILDOCC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
