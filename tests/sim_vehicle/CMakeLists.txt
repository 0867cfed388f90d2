# The by-wire vehicle simulator: car physics and ECU logic (unit), and the zeus-vehicle-sim
# process on a real vbus against a test process (integration).
zeus_gtest(NAME zeus_sim_vehicle_tests
  SOURCES model_test.cpp ecu_test.cpp
  LIBS zeus_sim_vehicle zeus_vehicle_adapter zeus_test_common
  LABELS unit)
zeus_gtest(NAME zeus_sim_vehicle_process_tests
  SOURCES sim_process_test.cpp
  LIBS zeus_sim_vehicle zeus_vehicle_adapter zeus_hal_can zeus_hal_common zeus_test_common
  LABELS integration
  TIMEOUT 60)
add_dependencies(zeus_sim_vehicle_process_tests zeus-vehicle-sim)
zeus_gtest(NAME zeus_sim_vehicle_gm_tests
  SOURCES gm_sim_test.cpp
  LIBS zeus_sim_vehicle zeus_vehicle_adapter zeus_test_common
  LABELS corpus)
