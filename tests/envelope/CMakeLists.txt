# The independent envelope checker: its own DBC-text reader, bit extraction and CRC, so that a
# bug shared with the product cannot hide itself; it must never link zeus_dbc, zeus_vehicle,
# zeus_vehicle_adapter or zeus_safety (tests/envelope/README.md).
add_library(zeus_envelope STATIC
  src/bits.cpp
  src/checker.cpp
  src/crc.cpp
  src/dbc_text.cpp
  src/profile.cpp
  src/rate_window.cpp
  src/recording.cpp)
zeus_target_defaults(zeus_envelope)
target_include_directories(zeus_envelope PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(zeus_envelope PUBLIC fmt::fmt PRIVATE yaml-cpp)

zeus_executable(NAME zeus-envelope-check
  SOURCES tools/zeus_envelope_check_main.cpp
  LIBS zeus_envelope CLI11::CLI11 fmt::fmt)

# Independence is checked, not promised: nothing the checker is built from links or includes
# the product's DBC, vehicle or safety code.
foreach(target zeus_envelope zeus-envelope-check)
  get_target_property(libs ${target} LINK_LIBRARIES)
  if(libs MATCHES "zeus_(dbc|vehicle|safety)")
    message(FATAL_ERROR "${target} must not link the product's libraries (found: ${libs})")
  endif()
endforeach()
add_test(NAME Envelope.IncludesNoProductHeader
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR} -P
          ${CMAKE_CURRENT_SOURCE_DIR}/independence_check.cmake)
set_tests_properties(Envelope.IncludesNoProductHeader PROPERTIES LABELS unit)

zeus_gtest(NAME zeus_envelope_unit_tests
  SOURCES bits_test.cpp crc_test.cpp dbc_text_test.cpp recording_test.cpp profile_test.cpp
          checker_test.cpp cli_test.cpp gm_test.cpp
  LIBS zeus_envelope
  LABELS unit)
add_dependencies(zeus_envelope_unit_tests zeus-envelope-check)

# The tests that read the product (the checker itself never does): its limit defaults are the
# safety core's, and frames the product's DBC library encodes agree with the checker's decoding.
zeus_gtest(NAME zeus_envelope_product_tests
  SOURCES defaults_test.cpp product_cross_test.cpp
  LIBS zeus_envelope zeus_safety zeus_dbc
  LABELS unit)

# End to end: a recording of the real stack on vbus passes, faults planted into copies of it
# are caught. Uses tests/integration's bench, configured after this directory because the bench
# itself links zeus_envelope (both are the top layer).
zeus_gtest(NAME zeus_envelope_integration_tests
  SOURCES planted_fault_test.cpp
  LIBS zeus_envelope zeus_itest_support
  LABELS integration
  TIMEOUT 120
  PROCESSORS 2)
add_dependencies(zeus_envelope_integration_tests zeusd zeus-vehicle-sim zeus-itest-commander)
