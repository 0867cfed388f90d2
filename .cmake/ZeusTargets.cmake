# Helpers that give every zeus target the same flags and every test the same shape.
include(GNUInstallDirs)

# Warnings as errors for our code only (third-party headers are included as SYSTEM).
function(zeus_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  if(ZEUS_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  # GCC 12 at -O3 reports -Wrestrict false positives inside std::string concatenation
  # (GCC bug 105651); the warning stays on for other compilers.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
endfunction()

if(ZEUS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ZEUS_FUZZ)
  # Libraries get coverage instrumentation; only fuzzer executables link the libFuzzer main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(ZEUS_COVERAGE)
  add_compile_options(--coverage -O0 -g)
  add_link_options(--coverage)
endif()

# zeus_library(NAME zeus_x SOURCES ... PUBLIC_LIBS ... PRIVATE_LIBS ... [INCLUDE dir])
# Public headers live in <dir>/include/zeus/<component>/, or in <dir>/<INCLUDE>/zeus/<component>/
# for a library that shares its directory with others and exposes only its own headers.
function(zeus_library)
  cmake_parse_arguments(Z "" "NAME;INCLUDE" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  if(NOT Z_INCLUDE)
    set(Z_INCLUDE include)
  endif()
  add_library(${Z_NAME} ${Z_SOURCES})
  zeus_target_defaults(${Z_NAME})
  zeus_public_headers(${Z_NAME} ${CMAKE_CURRENT_SOURCE_DIR}/${Z_INCLUDE})
  target_link_libraries(${Z_NAME} PUBLIC ${Z_PUBLIC_LIBS} PRIVATE ${Z_PRIVATE_LIBS})
endfunction()

# zeus_public_headers(target dir): `dir` (holding zeus/<component>/) is the target's include
# root in the build tree and is installed as <prefix>/include when the target is
# (.cmake/ZeusInstall.cmake).
function(zeus_public_headers target dir)
  get_target_property(type ${target} TYPE)
  set(scope PUBLIC)
  if(type STREQUAL "INTERFACE_LIBRARY")
    set(scope INTERFACE)
  endif()
  target_include_directories(${target} ${scope} $<BUILD_INTERFACE:${dir}>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_property(TARGET ${target} APPEND PROPERTY ZEUS_HEADER_DIRS ${dir})
endfunction()

# zeus_executable(NAME zeus-x SOURCES ... LIBS ...)
function(zeus_executable)
  cmake_parse_arguments(Z "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${Z_NAME} ${Z_SOURCES})
  zeus_target_defaults(${Z_NAME})
  target_link_libraries(${Z_NAME} PRIVATE ${Z_LIBS})
  set_target_properties(${Z_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  set_property(GLOBAL APPEND PROPERTY ZEUS_EXECUTABLES ${Z_NAME})
  # What every tool's --version prints.
  target_compile_definitions(${Z_NAME} PRIVATE ZEUS_VERSION="${PROJECT_VERSION}")
endfunction()

# zeus_gtest(NAME test_x SOURCES ... LIBS ... LABELS unit|integration|corpus|vm|slow [TIMEOUT s]
#            [PROCESSORS n])
# Each TEST() becomes its own ctest entry carrying the labels; GTEST_SKIP shows as skipped.
# PROCESSORS: cores a test's process tree keeps busy. Tests with hard timing bounds (a zeusd,
# a simulated car and a client, each with its own deadlines) declare 2 so that `ctest -j2` on a
# 2-core machine runs them alone instead of letting a neighbour starve the simulated car.
include(GoogleTest)
function(zeus_gtest)
  cmake_parse_arguments(Z "" "NAME;TIMEOUT;PROCESSORS" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT Z_LABELS)
    set(Z_LABELS unit)
  endif()
  if(NOT Z_PROCESSORS)
    set(Z_PROCESSORS 1)
  endif()
  if(NOT Z_TIMEOUT)
    set(Z_TIMEOUT 60)
  endif()
  add_executable(${Z_NAME} ${Z_SOURCES})
  zeus_target_defaults(${Z_NAME})
  # Integration tests run real processes against real deadlines: their main() measures the
  # machine's own stalls in the same run (tests/integration/support/itest_main.cpp).
  if("integration" IN_LIST Z_LABELS)
    set(main_library zeus_itest_main)
  else()
    set(main_library GTest::gtest_main)
  endif()
  target_link_libraries(${Z_NAME} PRIVATE ${Z_LIBS} GTest::gtest GTest::gmock ${main_library})
  target_compile_definitions(${Z_NAME} PRIVATE ZEUS_SHARED_DATA="${ZEUS_SHARED_DATA}"
                                               ZEUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               ZEUS_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set_target_properties(${Z_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  # Labels are attached after discovery: gtest_discover_tests flattens a list-valued LABELS
  # property to its first element, so a second include file labels the discovered names.
  gtest_discover_tests(${Z_NAME} DISCOVERY_MODE PRE_TEST TEST_LIST ${Z_NAME}_TESTS
    PROPERTIES TIMEOUT ${Z_TIMEOUT} SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
  set(labels_file "${CMAKE_CURRENT_BINARY_DIR}/${Z_NAME}_labels.cmake")
  file(WRITE "${labels_file}"
    "if(${Z_NAME}_TESTS)\n  set_tests_properties(\${${Z_NAME}_TESTS} PROPERTIES LABELS \"${Z_LABELS}\" PROCESSORS ${Z_PROCESSORS})\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_file}")
endfunction()

# zeus_benchmark(NAME bench_x SOURCES ... LIBS ...): built by default, run by ./zeus perf.
function(zeus_benchmark)
  cmake_parse_arguments(Z "" "NAME" "SOURCES;LIBS" ${ARGN})
  if(NOT ZEUS_BENCHMARKS)
    return()
  endif()
  add_executable(${Z_NAME} ${Z_SOURCES})
  zeus_target_defaults(${Z_NAME})
  target_link_libraries(${Z_NAME} PRIVATE ${Z_LIBS} benchmark::benchmark)
  target_compile_definitions(${Z_NAME} PRIVATE ZEUS_SHARED_DATA="${ZEUS_SHARED_DATA}"
                                               ZEUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${Z_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endfunction()

# zeus_fuzzer(NAME fuzz_x SOURCES ... LIBS ...): libFuzzer target, only with ZEUS_FUZZ (clang).
function(zeus_fuzzer)
  cmake_parse_arguments(Z "" "NAME" "SOURCES;LIBS" ${ARGN})
  if(NOT ZEUS_FUZZ)
    return()
  endif()
  add_executable(${Z_NAME} ${Z_SOURCES})
  zeus_target_defaults(${Z_NAME})
  target_compile_options(${Z_NAME} PRIVATE -fsanitize=fuzzer)
  target_link_options(${Z_NAME} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${Z_NAME} PRIVATE ${Z_LIBS})
  set_target_properties(${Z_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()
