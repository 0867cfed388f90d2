# MCAP recordings read by the ecosystem's reader (@mcap/core and @foxglove's ROS 2 decoder from
# npm, node from Debian): the recorder on a DDS domain of its own, rotating by size. The bench
# recording of zeusd --record-mcap is checked in tests/integration (zeusd_drivers_test.cpp).
zeus_gtest(NAME zeus_mcap_tests SOURCES recorder_test.cpp
  LIBS zeus_interface_record zeus_test_common nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 300)
