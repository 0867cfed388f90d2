# The reference autonomy's stages. The controller is checked against Ipopt solving the same
# problem written independently (ipopt_nmpc.cpp), which the benchmark runs beside it too.
add_library(zeus_test_ipopt_nmpc STATIC ipopt_nmpc.cpp)
zeus_target_defaults(zeus_test_ipopt_nmpc)
target_link_libraries(zeus_test_ipopt_nmpc PUBLIC zeus_reference_control
                                           PRIVATE PkgConfig::IPOPT Ceres::ceres)
target_include_directories(zeus_test_ipopt_nmpc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

zeus_gtest(NAME zeus_reference_control_tests
  SOURCES dense_qp_test.cpp nmpc_ipopt_test.cpp
  LIBS zeus_reference_control zeus_test_ipopt_nmpc LABELS unit)
zeus_benchmark(NAME bench_nmpc SOURCES ../bench/bench_nmpc.cpp
  LIBS zeus_reference_control zeus_test_ipopt_nmpc)
zeus_gtest(NAME zeus_reference_planning_tests
  SOURCES velocity_planner_test.cpp
  LIBS zeus_reference_planning zeus_reference_control LABELS unit)
zeus_gtest(NAME zeus_reference_tracking_tests
  SOURCES tracker_test.cpp
  LIBS zeus_reference_tracking LABELS unit)
zeus_gtest(NAME zeus_reference_perception_tests
  SOURCES perception_test.cpp
  LIBS zeus_reference_perception zeus_sim_world zeus_hal_lidar LABELS unit TIMEOUT 120)
zeus_benchmark(NAME bench_perception SOURCES ../bench/bench_perception.cpp
  LIBS zeus_reference_perception zeus_sim_world zeus_hal_lidar)
if(TARGET bench_perception)
  target_include_directories(bench_perception PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
zeus_gtest(NAME zeus_reference_route_tests
  SOURCES route_planner_test.cpp localiser_test.cpp mission_test.cpp object_rules_test.cpp
  LIBS zeus_reference_planning zeus_reference_localisation zeus_reference_mission zeus_sim_world
  LABELS unit TIMEOUT 120)
# The process end to end: zeus-sim in lockstep, zeusd and zeus-autonomy (autonomy_drive.hpp).
zeus_gtest(NAME zeus_reference_drive_tests
  SOURCES autonomy_e2e_test.cpp autonomy_drive.cpp
  LIBS zeus_itest_support zeus_test_common fmt::fmt nlohmann_json::nlohmann_json
  LABELS integration slow TIMEOUT 300 PROCESSORS 2)
add_dependencies(zeus_reference_drive_tests zeus-sim zeusd zeus-autonomy)
# The drive the end-to-end latency harness measures (tests/bench/harness_e2e_latency.sh).
add_executable(e2e_latency_drive e2e_latency_drive.cpp autonomy_drive.cpp)
zeus_target_defaults(e2e_latency_drive)
target_link_libraries(e2e_latency_drive PRIVATE zeus_itest_support zeus_test_common fmt::fmt
                                                nlohmann_json::nlohmann_json)
target_compile_definitions(e2e_latency_drive PRIVATE ZEUS_SHARED_DATA="${ZEUS_SHARED_DATA}"
                                                     ZEUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                     ZEUS_BINARY_DIR="${PROJECT_BINARY_DIR}")
set_target_properties(e2e_latency_drive PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                   ${CMAKE_BINARY_DIR}/tests)
add_dependencies(e2e_latency_drive zeus-sim zeusd zeus-autonomy)
