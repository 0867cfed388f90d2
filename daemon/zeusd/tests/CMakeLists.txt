# Unit tests of the daemon's process plumbing (no other process, milliseconds each).
zeus_gtest(NAME zeus_daemon_unit_tests
  SOURCES
    config_test.cpp
    deadline_monitor_test.cpp
    driver_worker_test.cpp
    event_loop_test.cpp
    shutdown_sequencer_test.cpp
  LIBS zeus_daemon_core
  LABELS unit)
