zeus_gtest(NAME zeus_calibration_tests SOURCES pose_refinement_test.cpp LIBS zeus_calibration
  LABELS unit)
