# zeus-bench: its flags and resources (unit), and whole benches as a user runs them
# (integration): stopped through a closed pipe, by Ctrl-C, by SIGKILL of the supervisor, a child
# that dies, a taken port or domain, two benches side by side, the full route drive, and (slow)
# the timed must-show run and the secured bench.
zeus_gtest(NAME zeus_bench_unit_tests
  SOURCES options_test.cpp route_test.cpp plan_test.cpp
  LIBS zeus_bench_core zeus_client_route zeus_hal_config zeus_daemon_core zeus_sim_world
  LABELS unit)

zeus_gtest(NAME zeus_bench_integration_tests
  SOURCES bench_run.cpp hygiene_test.cpp resources_test.cpp
  LIBS zeus_bench_core zeus_itest_support zeus_interface
  LABELS integration
  TIMEOUT 240
  PROCESSORS 2)
add_dependencies(zeus_bench_integration_tests zeus-bench zeusd zeus-sim
                 zeus-example-route-follower)

zeus_gtest(NAME zeus_bench_session_tests
  SOURCES bench_run.cpp bench_session_test.cpp
  LIBS zeus_itest_support zeus_test_common nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 180
  PROCESSORS 2)
add_dependencies(zeus_bench_session_tests zeus-bench zeusd zeus-sim zeus-example-route-follower)

# The bench as a new user runs it: `--headless --duration 60` on the default scenario,
# and a --secure bench on its throw-away key set (slow: a minute each).
zeus_gtest(NAME zeus_bench_world_tests
  SOURCES bench_run.cpp bench_world_test.cpp
  LIBS zeus_itest_support zeus_test_common nlohmann_json::nlohmann_json
  LABELS integration slow
  TIMEOUT 300
  PROCESSORS 2)
add_dependencies(zeus_bench_world_tests zeus-bench zeusd zeus-sim zeus-example-route-follower
                 zeusctl)

# The whole bench recorded by zeus-record beside it and read back by @mcap/core (slow: a bench
# of 20 s, ZEUS_TEST_RECORDING_SECONDS for longer).
zeus_gtest(NAME zeus_bench_recording_tests
  SOURCES bench_run.cpp bench_recording_test.cpp
  LIBS zeus_itest_support zeus_test_common zeus_dbc nlohmann_json::nlohmann_json
  LABELS "integration;slow"
  TIMEOUT 300
  PROCESSORS 2)
add_dependencies(zeus_bench_recording_tests zeus-bench zeusd zeus-sim zeus-example-route-follower
                 zeus-record)
