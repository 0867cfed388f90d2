# Real-kernel CAN tests in a QEMU guest (label vm). run_in_vm.sh boots the host's kernel with
# vcan0/vcan1 up and runs one command inside; the socketcan tests run as one batch per boot,
# the zeusd scenario (zeusd_vm_test.sh) as another.
# Other folders reuse it: see docs/can.md ("VM harness").

# Not a zeus_gtest: its tests need vcan, so ctest runs the binary inside the guest only.
add_executable(zeus_socketcan_vm_tests socketcan_vm_test.cpp)
zeus_target_defaults(zeus_socketcan_vm_tests)
target_include_directories(zeus_socketcan_vm_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../hal_can)
target_link_libraries(zeus_socketcan_vm_tests PRIVATE zeus_hal_can GTest::gtest GTest::gtest_main)
set_target_properties(zeus_socketcan_vm_tests PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

add_test(NAME vm.socketcan
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_in_vm.sh --cache ${CMAKE_BINARY_DIR}/vm --timeout 200
          -- ${CMAKE_CURRENT_SOURCE_DIR}/can_suite.sh ${CMAKE_BINARY_DIR})
# 77 = no qemu/kernel on this machine; one guest at a time (each takes both cores).
set_tests_properties(vm.socketcan PROPERTIES REQUIRED_FILES "${CMAKE_BINARY_DIR}/bin/zeus-can"
 LABELS vm SKIP_RETURN_CODE 77 TIMEOUT 240
  RESOURCE_LOCK zeus_vm PROCESSORS 2)

# zeusd scenario on vcan0: engage/follow, SIGKILL safe stop, cansend override, silence FAULT.
# Timed in the guest's instruction-counted clock (--icount 0: 1 ns per instruction, idle time
# skipped) on one vCPU (SMP bring-up hangs under icount): plain TCG on a loaded 2-core host
# starves the guest by hundreds of ms, so its clocks would measure the host's load, not zeusd.
zeus_executable(NAME zeus-vm-freeze-inject SOURCES freeze_and_inject.cpp LIBS zeus_hal_can zeus_dbc)
add_test(NAME vm.zeusd COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/zeusd_vm_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(vm.zeusd PROPERTIES
  REQUIRED_FILES "${CMAKE_BINARY_DIR}/bin/zeusd;${CMAKE_BINARY_DIR}/bin/zeus-vehicle-sim;${CMAKE_BINARY_DIR}/bin/zeus-itest-commander;${CMAKE_BINARY_DIR}/bin/zeus-dbc;${CMAKE_BINARY_DIR}/bin/zeus-envelope-check"
  LABELS vm SKIP_RETURN_CODE 77 TIMEOUT 320 RESOURCE_LOCK zeus_vm PROCESSORS 2)

# zeusd's view of its bus on vcan0 (zeusd_bus_scenario.sh): a stall's queued feedback judged by
# its kernel receive stamp, cansend / zeus-can replay of zeusd's own ids, a controller error
# frame. STANDBY only, so no client: one boot, four injections, each a bounded wait.
add_test(NAME vm.zeusd_bus
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_in_vm.sh --cache ${CMAKE_BINARY_DIR}/vm
          --out ${CMAKE_BINARY_DIR}/vm/zeusd-bus-out --timeout 240 --icount 0 --smp 1
          -- ${CMAKE_CURRENT_SOURCE_DIR}/zeusd_bus_scenario.sh ${CMAKE_BINARY_DIR})
set_tests_properties(vm.zeusd_bus PROPERTIES
  REQUIRED_FILES "${CMAKE_BINARY_DIR}/bin/zeusd;${CMAKE_BINARY_DIR}/bin/zeus-vehicle-sim;${CMAKE_BINARY_DIR}/bin/zeus-dbc;${CMAKE_BINARY_DIR}/bin/zeus-can"
  LABELS vm SKIP_RETURN_CODE 77 TIMEOUT 280 RESOURCE_LOCK zeus_vm PROCESSORS 2)

# The fault matrix's CAN cells on vcan0 (fault_matrix_scenario.sh): the integration tests that
# run them on vbus, inside the guest with ZEUS_ITEST_CAN_BUS=socketcan:vcan0, the cells listed by
# the one table (tests/integration/fault_matrix.cpp). Instruction-counted like vm.zeusd: the
# cells' deadlines are 10-140 ms.
add_test(NAME vm.fault_matrix
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_in_vm.sh --cache ${CMAKE_BINARY_DIR}/vm
          --out ${CMAKE_BINARY_DIR}/vm/fault-matrix-out --timeout 1500 --icount 0 --smp 1 --mem 2048
          -- ${CMAKE_CURRENT_SOURCE_DIR}/fault_matrix_scenario.sh ${CMAKE_BINARY_DIR})
set_tests_properties(vm.fault_matrix PROPERTIES
  REQUIRED_FILES "${CMAKE_BINARY_DIR}/tests/zeus_fault_matrix_cells;${CMAKE_BINARY_DIR}/tests/zeus_fault_matrix_tests;${CMAKE_BINARY_DIR}/tests/zeus_bus_integration_tests;${CMAKE_BINARY_DIR}/tests/zeus_integration_tests;${CMAKE_BINARY_DIR}/bin/zeusd;${CMAKE_BINARY_DIR}/bin/zeus-vehicle-sim;${CMAKE_BINARY_DIR}/bin/zeus-itest-commander;${CMAKE_BINARY_DIR}/bin/zeus-can"
  LABELS vm SKIP_RETURN_CODE 77 TIMEOUT 1560 RESOURCE_LOCK zeus_vm PROCESSORS 2)
