# MCAP recordings read by the ecosystem's reader (@mcap/core and @foxglove's ROS 2 decoder from
# npm, node from Debian): the recorder on a DDS domain of its own, rotating by size. The bench
# recording of zeusd --record-mcap is checked in tests/integration (zeusd_drivers_test.cpp).
zeus_gtest(NAME zeus_mcap_tests SOURCES recorder_test.cpp
  LIBS zeus_interface_record zeus_test_common nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 300)
# Each ROS 2 definition a recording carries against the type its IDL compiles to (pure).
zeus_gtest(NAME zeus_ros2_schema_tests SOURCES ros2_schema_test.cpp
  LIBS zeus_interface_record fmt::fmt)
# The writer's chunk compressions (none, zstd, lz4) read back by @mcap/core.
zeus_gtest(NAME zeus_mcap_writer_tests SOURCES mcap_writer_test.cpp
  LIBS zeus_hal_mcap zeus_test_common nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 300)
