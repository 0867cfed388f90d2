# The hal's shared helpers: health reporting, the bounded hand-off queue, the abandonable thread.
zeus_gtest(NAME zeus_hal_common_tests
  SOURCES bounded_queue_test.cpp abandonable_thread_test.cpp health_test.cpp
  LIBS zeus_hal_common Threads::Threads
  LABELS unit)
