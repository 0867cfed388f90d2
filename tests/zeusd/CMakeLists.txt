# Unit tests of the daemon's process plumbing (no other process, milliseconds each).
zeus_gtest(NAME zeus_daemon_unit_tests
  SOURCES
    command_stamp_test.cpp
    config_test.cpp
    transforms_config_test.cpp
    deadline_monitor_test.cpp
    driver_worker_test.cpp
    event_loop_test.cpp
    memory_lock_test.cpp
    process_threads_test.cpp
    realtime_test.cpp
    shutdown_sequencer_test.cpp
    step_scheduler_test.cpp
  LIBS zeus_daemon_core
  LABELS unit)

# The sensor adapters' message conversions (needs the daemon library and its hal drivers).
zeus_gtest(NAME zeus_daemon_sensor_tests
  SOURCES sensor_messages_test.cpp
  LIBS zeus_daemon
  LABELS unit)
zeus_gtest(NAME zeus_daemon_recorder_tests
  SOURCES bus_recorder_test.cpp
  LIBS zeus_daemon
  LABELS unit)
# The bus side: receive stamps, foreign senders, controller state.
zeus_gtest(NAME zeus_daemon_bus_tests
  SOURCES bus_intake_test.cpp
  LIBS zeus_daemon
  LABELS unit)
# The requests zeusd holds itself (its own stops, the local socket's) and their answers.
zeus_gtest(NAME zeus_daemon_request_tests
  SOURCES request_inbox_test.cpp
  LIBS zeus_daemon
  LABELS unit)
# The local stop socket (the stop path that needs no DDS), over a real AF_UNIX socket.
zeus_gtest(NAME zeus_daemon_local_stop_tests
  SOURCES local_stop_test.cpp
  LIBS zeus_daemon
  LABELS unit)
