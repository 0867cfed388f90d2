# Autonomy link tests: pure rules (unit), real DDS participants in real processes on loopback
# (integration), and two hosts in two network namespaces (integration, needs root + ip netns).
zeus_gtest(NAME link_unit_tests
  SOURCES authority_test.cpp adapter_test.cpp names_test.cpp request_queue_test.cpp
          wire_codes_test.cpp capabilities_test.cpp security_log_test.cpp transforms_test.cpp
  LIBS zeus_link_authority zeus_link_codes zeus_interface zeus_client zeus_test_common
  LABELS unit)

# The process on the other end of the link in integration tests.
add_executable(link_peer link_peer.cpp)
zeus_target_defaults(link_peer)
target_link_libraries(link_peer PRIVATE zeus_link zeus_client CLI11::CLI11)
set_target_properties(link_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

zeus_gtest(NAME link_integration_tests
  SOURCES roundtrip_test.cpp liveliness_test.cpp zeusctl_test.cpp lease_test.cpp process.cpp
  LIBS zeus_link zeus_client zeus_test_common
  LABELS integration
  TIMEOUT 60)
add_dependencies(link_integration_tests link_peer zeusctl)

# DDS Security: real certificates made at test time, real participants; the capture needs
# CAP_NET_RAW (skipped with a message without it).
zeus_gtest(NAME link_security_tests
  SOURCES security_test.cpp process.cpp
  LIBS zeus_client zeus_interface zeus_test_common PkgConfig::PCAP
  LABELS integration
  TIMEOUT 120)
add_dependencies(link_security_tests link_peer)

zeus_gtest(NAME link_netns_tests
  SOURCES netns_test.cpp process.cpp
  LIBS zeus_link zeus_client zeus_test_common
  LABELS integration
  TIMEOUT 60)
add_dependencies(link_netns_tests link_peer)

# bench_dds_link lives in tests/bench (./zeus perf runs it; harness_dds.sh compares with ddsperf).
zeus_benchmark(NAME bench_dds_link SOURCES ${PROJECT_SOURCE_DIR}/tests/bench/bench_dds_link.cpp
  LIBS zeus_interface)

# Command latency client send -> CAN frame on the bus, through a real zeusd on vbus (the
# integration tests' bench support starts zeusd and the vehicle simulator).
zeus_benchmark(NAME bench_command_latency
  SOURCES ${PROJECT_SOURCE_DIR}/tests/bench/bench_command_latency.cpp
  LIBS zeus_itest_support zeus_client zeus_interface)
if(ZEUS_BENCHMARKS)
  add_dependencies(bench_command_latency zeusd zeus-vehicle-sim zeus-itest-commander)
endif()

# The stop path: hostile and crowding participants (link_forger; link_legacy_names writes
# the old unbounded Request type) against a real zeusd, zeus-vehicle-sim and zeusctl.
add_executable(link_forger forger.cpp)
zeus_target_defaults(link_forger)
target_link_libraries(link_forger PRIVATE zeus_interface zeus_link_codes CLI11::CLI11)
set_target_properties(link_forger PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

idlc_generate(TARGET link_legacy_idl FILES idl/legacy_request.idl FEATURES case-sensitive
  DEFAULT_EXTENSIBILITY final)
add_executable(link_legacy_names legacy_names.cpp)
target_compile_features(link_legacy_names PRIVATE cxx_std_20)  # generated C: not our warnings
target_link_libraries(link_legacy_names PRIVATE link_legacy_idl zeus_interface)
set_target_properties(link_legacy_names PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

zeus_gtest(NAME link_stop_path_tests
  SOURCES stop_path_test.cpp
  LIBS zeus_itest_support zeus_client zeus_interface
  LABELS integration
  TIMEOUT 120
  PROCESSORS 2)
add_dependencies(link_stop_path_tests zeusd zeus-vehicle-sim zeus-itest-commander zeusctl
                 link_forger link_legacy_names)
