zeus_gtest(NAME test_io
  SOURCES io_test.cpp
  LIBS zeus_hal_io
  LABELS integration)
