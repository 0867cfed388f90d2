# Calibration: formats and algorithms (unit), the synthetic rig, the ACFR corpus (corpus).
zeus_gtest(NAME zeus_calibration_io_tests SOURCES io_test.cpp
  LIBS zeus_calibration zeus::pcl LABELS unit)
