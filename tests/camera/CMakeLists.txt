# Camera tests: unit (folder, file, JPEG, errors), integration (driver reading zeus-camera-sim).
zeus_gtest(NAME zeus_camera_unit_tests SOURCES camera_test.cpp
  LIBS zeus_hal_camera zeus_sim_camera zeus_test_common LABELS unit TIMEOUT 60)
zeus_gtest(NAME zeus_camera_live_tests SOURCES live_test.cpp
  LIBS zeus_hal_camera zeus_sim_camera LABELS integration TIMEOUT 90)
add_dependencies(zeus_camera_live_tests zeus-camera-sim)
