zeus_gtest(NAME zeus_calibration_tests SOURCES test_pose_refinement.cpp LIBS zeus_calibration
  LABELS unit)
