cmake_minimum_required(VERSION 3.25)
project(zeus VERSION 0.1.0 DESCRIPTION "Vehicle-interface stack for by-wire research cars" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ZEUS_WERROR "Treat warnings in zeus code as errors" ON)
option(ZEUS_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(ZEUS_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(ZEUS_COVERAGE "Instrument for gcovr line/branch coverage" OFF)
option(ZEUS_BENCHMARKS "Build Google Benchmark targets under tests/bench" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/.cmake)
include(ZeusDependencies)
include(ZeusTargets)
include(ZeusLayers)

# Where shared corpora live (../shared/data beside the checkout); tests skip when absent.
set(ZEUS_SHARED_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH "Public test corpora")

include(CTest)
enable_testing()

# Lowest layer first (.cmake/layers.txt), so every target a directory links is defined before it.
add_subdirectory(dbc)
add_subdirectory(hal)
add_subdirectory(dbc/tools)  # layer 3, after the hal/common it uses
add_subdirectory(daemon)
add_subdirectory(autonomy)
add_subdirectory(calibration)
add_subdirectory(tests)

# What `cmake --install` and CPack install (libraries, headers, CMake package, programs, data).
include(ZeusInstall)

# Every target link and every target's sources, for the layer check (tests/layers).
zeus_write_link_graph(${CMAKE_BINARY_DIR}/layer_links.txt ${CMAKE_BINARY_DIR}/layer_sources.txt)
