# Process-level integration tests (label integration): real zeusd, zeus-vehicle-sim and client
# processes on a per-test vbus and DDS domain. tests/vm runs the same scenario on a real vcan.
# The commanding client, a separate process so tests can SIGKILL/SIGSTOP it.
zeus_executable(NAME zeus-itest-commander
  SOURCES commander.cpp
  LIBS zeus_client zeus_interface CLI11::CLI11 fmt::fmt)
# The machine's own jitter beside a long run (tests/bench/harness_soak.sh): a SCHED_FIFO thread
# pinned per CPU, every stall listed when it is stopped.
add_library(zeus_itest_jitter_probe STATIC support/jitter_probe.cpp)
zeus_target_defaults(zeus_itest_jitter_probe)
target_include_directories(zeus_itest_jitter_probe PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(zeus_itest_jitter_probe PUBLIC zeus_daemon_core fmt::fmt Threads::Threads)
zeus_executable(NAME zeus-itest-jitter
  SOURCES jitter_main.cpp
  LIBS zeus_itest_jitter_probe CLI11::CLI11 fmt::fmt)
# main() of every integration test binary (zeus_gtest links it for the label integration):
# GoogleTest's, and a test that fails while the machine itself stalled is run once more.
add_library(zeus_itest_main STATIC support/itest_main.cpp)
zeus_target_defaults(zeus_itest_main)
target_link_libraries(zeus_itest_main PUBLIC zeus_itest_jitter_probe GTest::gtest)

add_library(zeus_itest_support STATIC
  support/bench.cpp
  support/bus_probe.cpp
  support/can_injector.cpp
  support/child_process.cpp
  support/ports.cpp
  support/sim_control.cpp
  support/udp_partition.cpp)
zeus_target_defaults(zeus_itest_support)
target_include_directories(zeus_itest_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(zeus_itest_support PRIVATE ZEUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                      ZEUS_BINARY_DIR="${PROJECT_BINARY_DIR}")
# zeus_envelope: the independent checker every bench runs over zeusd's recording at its end.
target_link_libraries(zeus_itest_support PUBLIC zeus_vehicle_adapter zeus_hal_can zeus_dbc
                                                nlohmann_json::nlohmann_json zeus_test_common
                                                zeus_envelope zeus_itest_jitter_probe
                                                GTest::gtest fmt::fmt)

# The fault matrix: one table (fault_matrix.cpp) that drives FaultMatrix.Cell/* and is
# docs/safety.md's table (checked by the unit tests FaultMatrixDoc.*).
add_library(zeus_fault_matrix STATIC fault_matrix.cpp)
zeus_target_defaults(zeus_fault_matrix)
target_include_directories(zeus_fault_matrix PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The cells that run on a kernel vcan too, for tests/vm's guest (vm.fault_matrix).
add_executable(zeus_fault_matrix_cells fault_matrix_cells.cpp)
zeus_target_defaults(zeus_fault_matrix_cells)
target_link_libraries(zeus_fault_matrix_cells PRIVATE zeus_fault_matrix)
set_target_properties(zeus_fault_matrix_cells PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
zeus_gtest(NAME zeus_fault_matrix_doc_tests
  SOURCES fault_matrix_doc_test.cpp
  LIBS zeus_fault_matrix)
zeus_gtest(NAME zeus_fault_matrix_tests
  SOURCES fault_matrix_test.cpp
  LIBS zeus_itest_support zeus_fault_matrix zeus_hal_common
  LABELS integration
  TIMEOUT 90
  PROCESSORS 2)
add_dependencies(zeus_fault_matrix_tests zeusd zeus-vehicle-sim zeus-itest-commander zeus-gnss-sim)

# zeusd beside stress-ng (label load only: it loads every core of the machine for 20 s, so the
# integration set does not run it; alone: ctest -L load).
zeus_gtest(NAME zeus_load_tests
  SOURCES zeusd_load_test.cpp
  LIBS zeus_itest_support
  LABELS load
  TIMEOUT 120
  PROCESSORS 2)
add_dependencies(zeus_load_tests zeusd zeus-vehicle-sim zeus-itest-commander)
set(load_lock_file "${CMAKE_CURRENT_BINARY_DIR}/zeus_load_tests_lock.cmake")
file(WRITE "${load_lock_file}"
  "if(zeus_load_tests_TESTS)\n  set_tests_properties(\${zeus_load_tests_TESTS} PROPERTIES RUN_SERIAL TRUE)\nendif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${load_lock_file}")

zeus_gtest(NAME zeus_integration_tests
  SOURCES zeusd_link_test.cpp zeusd_vehicle_test.cpp
  LIBS zeus_itest_support zeus_client zeus_interface
  LABELS integration
  TIMEOUT 90
  PROCESSORS 2)
# The processes under test are built with the tests.
add_dependencies(zeus_integration_tests zeusd zeus-vehicle-sim zeus-itest-commander zeus-record)

# What zeusd sees on its bus and what it puts there (foreign senders, receive stamps, the
# simulated ECU, curvature in closed loop, every frame's rules): their own binary, so they run
# and fail on their own.
zeus_gtest(NAME zeus_bus_integration_tests
  SOURCES zeusd_bus_test.cpp zeusd_curvature_test.cpp zeusd_frames_on_bus_test.cpp
  LIBS zeus_itest_support zeus_client zeus_interface
  LABELS integration
  TIMEOUT 90
  PROCESSORS 2)
add_dependencies(zeus_bus_integration_tests zeusd zeus-vehicle-sim zeus-itest-commander zeus-can)

# zeusd running the GNSS, LIDAR and camera drivers against their simulators, end to end; its
# own binary because it alone needs the sensor simulators.
zeus_gtest(NAME zeus_driver_integration_tests
  SOURCES zeusd_drivers_test.cpp zeusd_camera_jpeg_test.cpp
  LIBS zeus_itest_support zeus_client zeus_interface zeus_sim_camera
  LABELS integration
  TIMEOUT 120
  PROCESSORS 2)
add_dependencies(zeus_driver_integration_tests zeusd zeus-vehicle-sim zeus-itest-commander
                 zeus-gnss-sim zeus-lidar-sim zeus-camera-sim)
# Each driver test runs six processes plus ~3 MB/s of DDS traffic: two at once on a 2-core
# machine starve each other's control loops, so ctest -j runs them one after the other (other
# tests still run beside them).
set(driver_lock_file "${CMAKE_CURRENT_BINARY_DIR}/zeus_driver_integration_tests_lock.cmake")
file(WRITE "${driver_lock_file}"
  "if(zeus_driver_integration_tests_TESTS)\n  set_tests_properties(\${zeus_driver_integration_tests_TESTS} PROPERTIES RESOURCE_LOCK zeus_sensor_simulators)\nendif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${driver_lock_file}")

# rt/tf_static: zeus-calib's result through zeusd to a late-joining client, zeusctl and the MCAP
# recording.
zeus_gtest(NAME zeus_tf_integration_tests
  SOURCES zeusd_tf_static_test.cpp
  LIBS zeus_itest_support zeus_client zeus_interface yaml-cpp nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 120)
add_dependencies(zeus_tf_integration_tests zeusd zeus-vehicle-sim zeus-itest-commander zeus-calib
                 zeusctl)
