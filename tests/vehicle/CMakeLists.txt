# Vehicle profiles: loading/validation, the zeus_dbw wire format both ways, the frame-level
# property test through the real safety core, and the GM profile on opendbc's DBC (corpus).
zeus_gtest(NAME zeus_vehicle_tests
  SOURCES profile_test.cpp codec_test.cpp gear_test.cpp
  LIBS zeus_vehicle_adapter zeus_test_common yaml-cpp
  LABELS unit)
zeus_gtest(NAME zeus_vehicle_property_tests
  SOURCES property_test.cpp
  LIBS zeus_vehicle_adapter zeus_test_common
  LABELS unit slow
  TIMEOUT 120)
zeus_gtest(NAME zeus_vehicle_frame_check_tests
  SOURCES frame_check_test.cpp
  LIBS zeus_vehicle_adapter zeus_test_common
  LABELS unit)
# Separate binary: it replaces the global operator new to count allocations in step().
zeus_gtest(NAME zeus_vehicle_alloc_tests
  SOURCES step_alloc_test.cpp
  LIBS zeus_vehicle_adapter zeus_test_common zeus_test_counting_new
  LABELS unit)
zeus_gtest(NAME zeus_vehicle_gm_tests
  SOURCES gm_profile_test.cpp
  LIBS zeus_vehicle_adapter zeus_test_common
  LABELS corpus)

# Per-control-cycle encode/decode cost of each profile (tests/bench/bench_vehicle.cpp).
zeus_benchmark(NAME bench_vehicle
  SOURCES ${PROJECT_SOURCE_DIR}/tests/bench/bench_vehicle.cpp
  LIBS zeus_vehicle_adapter zeus_test_common)
