zeus_gtest(NAME zeus_io_tests
  SOURCES io_test.cpp
  LIBS zeus_hal_io zeus_test_common
  LABELS integration)
