# zeusctl: the action parser and the status view (unit), and zeusctl driven by hand against real zeusd and
# zeus-vehicle-sim processes (integration): in tmux panes, as a chain, interrupted; plus the
# client example's shift to D (the whole `./zeus bench` session is tests/zeus_bench).
zeus_gtest(NAME zeusctl_unit_tests
  SOURCES actions_test.cpp view_test.cpp
  LIBS zeusctl_core
  LABELS unit)

zeus_gtest(NAME zeusctl_integration_tests
  SOURCES bench.cpp support.cpp tmux_test.cpp chain_test.cpp example_sine_test.cpp
  LIBS zeus_itest_support nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 60
  PROCESSORS 2)
add_dependencies(zeusctl_integration_tests zeusd zeus-vehicle-sim zeus-gnss-sim zeus-lidar-sim
                 zeus-camera-sim zeusctl zeus-example-sine)
