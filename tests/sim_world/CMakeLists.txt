# World simulator: map, geometry, actors and sensors against analytic values.
zeus_gtest(NAME zeus_sim_world_unit_tests
  SOURCES map_test.cpp world_test.cpp lidar_renderer_test.cpp camera_renderer_test.cpp
          scenario_test.cpp judge_test.cpp session_test.cpp gnss_solution_test.cpp
  LIBS zeus_sim_world zeus_hal_gnss LABELS unit)
zeus_gtest(NAME zeus_sim_world_corpus_tests
  SOURCES lidar_corpus_test.cpp
  LIBS zeus_sim_world LABELS corpus)
zeus_benchmark(NAME bench_sim_world SOURCES ../bench/bench_sim_world.cpp LIBS zeus_sim_world)
# zeus-sim as a process: lockstep determinism, errors at their place.
zeus_gtest(NAME zeus_sim_process_tests
  SOURCES zeus_sim_process_test.cpp
  LIBS zeus_itest_support zeus_interface LABELS integration TIMEOUT 300)
add_dependencies(zeus_sim_process_tests zeus-sim)
