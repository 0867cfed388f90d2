# CAN HAL tests: pure units, vbus between real nodes and processes. The socketcan tests need a
# kernel with vcan and run inside the QEMU guest (tests/vm).
get_target_property(zeus_can_dir zeus_hal_can SOURCE_DIR)
set(zeus_can_src ${zeus_can_dir}/src)

zeus_gtest(NAME zeus_can_unit_tests SOURCES can_unit_test.cpp LIBS zeus_hal_can LABELS unit)
target_include_directories(zeus_can_unit_tests PRIVATE ${zeus_can_src})

zeus_executable(NAME vbus_test_node SOURCES vbus_test_node.cpp LIBS zeus_hal_can CLI11::CLI11)
set_target_properties(vbus_test_node PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

zeus_gtest(NAME zeus_can_vbus_tests SOURCES vbus_test.cpp LIBS zeus_hal_can Threads::Threads
  LABELS integration TIMEOUT 60)
add_dependencies(zeus_can_vbus_tests vbus_test_node)

# bench_can lives in tests/bench (./zeus perf runs it); tests/bench has no CMakeLists of its own.
zeus_benchmark(NAME bench_can SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/../bench/bench_can.cpp
  LIBS zeus_hal_can Threads::Threads)

zeus_gtest(NAME zeus_can_log_tests SOURCES bus_log_test.cpp LIBS zeus_hal_can_log Threads::Threads
  LABELS integration TIMEOUT 60)
add_dependencies(zeus_can_log_tests zeus-can)
