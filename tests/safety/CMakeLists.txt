# The safety core's tests: pure, fake clock, label `safety` (the CI coverage tree runs -L safety).

# The fake car (rig) and the random-stream property checkers, shared by tests and bench_safety.
add_library(zeus_safety_test_support STATIC rig.cpp property_streams.cpp safe_stop_streams.cpp)
zeus_target_defaults(zeus_safety_test_support)
target_include_directories(zeus_safety_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(zeus_safety_test_support PUBLIC zeus_safety)

zeus_gtest(NAME zeus_safety_tests
  SOURCES
    envelope_test.cpp
    command_test.cpp
    transitions_test.cpp
    override_test.cpp
    safe_stop_test.cpp
    rx_checks_test.cpp
    health_test.cpp
    tx_whitelist_test.cpp
    tx_decode_test.cpp
    steer_torque_test.cpp
    validate_test.cpp
    limit_table_test.cpp
    limit_docs_test.cpp
    strings_test.cpp
    property_test.cpp
    gear_test.cpp
    lease_test.cpp
    bus_ecu_test.cpp
    speed_test.cpp
  LIBS zeus_safety_test_support
  LABELS unit
  TIMEOUT 120)
# Every test here also carries `safety` (what the coverage tree runs). Set on the directory:
# zeus_gtest's LABELS with two values reaches set_tests_properties flattened, keeping only one.
set_property(DIRECTORY PROPERTY LABELS safety)
# The envelope helpers are internal (not public API) but tested directly at their bounds.
target_include_directories(zeus_safety_tests PRIVATE ${PROJECT_SOURCE_DIR}/daemon/safety/src)

# step() cost against a plain-clamp baseline, and the 10^6-stream property run (./zeus perf).
zeus_benchmark(NAME bench_safety
  SOURCES ${PROJECT_SOURCE_DIR}/tests/bench/bench_safety.cpp
  LIBS zeus_safety_test_support)
