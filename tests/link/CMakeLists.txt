# Autonomy link tests: pure rules (unit), real DDS participants in real processes on loopback
# (integration), and two hosts in two network namespaces (integration, needs root + ip netns).
zeus_gtest(NAME link_unit_tests
  SOURCES authority_test.cpp adapter_test.cpp names_test.cpp
  LIBS zeus_link_authority zeus_interface
  LABELS unit)

# The process on the other end of the link in integration tests.
add_executable(link_peer link_peer.cpp)
zeus_target_defaults(link_peer)
target_link_libraries(link_peer PRIVATE zeus_link zeus_client CLI11::CLI11)
set_target_properties(link_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

zeus_gtest(NAME link_integration_tests
  SOURCES roundtrip_test.cpp liveliness_test.cpp zeusctl_test.cpp process.cpp
  LIBS zeus_link zeus_client zeus_test_common
  LABELS integration
  TIMEOUT 60)
add_dependencies(link_integration_tests link_peer)
if(TARGET zeusctl)
  add_dependencies(link_integration_tests zeusctl)
endif()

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
if(TARGET zeus_itest_support)
  zeus_benchmark(NAME bench_command_latency
    SOURCES ${PROJECT_SOURCE_DIR}/tests/bench/bench_command_latency.cpp
    LIBS zeus_itest_support zeus_client zeus_interface)
  if(TARGET bench_command_latency)
    foreach(exe zeusd zeus-vehicle-sim zeus-itest-commander)
      if(TARGET ${exe})
        add_dependencies(bench_command_latency ${exe})
      endif()
    endforeach()
  endif()
endif()
