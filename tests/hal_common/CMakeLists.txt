# The hal's shared helpers: health reporting, the bounded hand-off queue, the abandonable thread,
# the clock, the retry back-off, the reading loop, the URI grammar and the strict YAML reader.
zeus_gtest(NAME zeus_hal_common_tests
  SOURCES bounded_queue_test.cpp abandonable_thread_test.cpp health_test.cpp clock_test.cpp
          reading_loop_test.cpp backoff_test.cpp
  LIBS zeus_hal_common Threads::Threads
  LABELS unit)
zeus_gtest(NAME zeus_hal_uri_tests SOURCES uri_test.cpp LIBS zeus_hal_uri zeus_test_common
  LABELS unit)
zeus_gtest(NAME zeus_hal_config_tests SOURCES yaml_reader_test.cpp
  LIBS zeus_hal_config zeus_test_common LABELS unit)
