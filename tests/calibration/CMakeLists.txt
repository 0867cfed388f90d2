# Calibration: formats and algorithms (unit), the synthetic rig, the ACFR corpus (corpus).
zeus_gtest(NAME zeus_calibration_io_tests SOURCES io_test.cpp
  LIBS zeus_calibration zeus::pcl fmt::fmt LABELS unit)
zeus_gtest(NAME zeus_calibration_cluster_tests SOURCES euclidean_clusters_test.cpp
  plane_ransac_test.cpp LIBS zeus_calibration zeus::pcl LABELS unit)
zeus_gtest(NAME zeus_calibration_corpus_tests SOURCES acfr_corpus_test.cpp
  LIBS zeus_calibration LABELS corpus TIMEOUT 300)
zeus_gtest(NAME zeus_calibration_synthetic_tests SOURCES synthetic_rig_test.cpp
  LIBS zeus_calibration zeus_hal_lidar LABELS slow TIMEOUT 1800)
zeus_benchmark(NAME bench_calibration SOURCES ../bench/bench_calibration.cpp LIBS zeus_calibration)
zeus_gtest(NAME zeus_calibration_cli_tests SOURCES cli_test.cpp LIBS zeus_test_common LABELS unit)
add_dependencies(zeus_calibration_cli_tests zeus-calib)
zeus_gtest(NAME zeus_calibration_capture_tests SOURCES capture_test.cpp
  LIBS zeus_calibration zeus_sim_world zeus_interface zeus_itest_support zeus_test_common
  LABELS integration TIMEOUT 240)
add_dependencies(zeus_calibration_capture_tests zeus-calib)
zeus_gtest(NAME zeus_calibration_capture_logic_tests SOURCES capture_logic_test.cpp
  LIBS zeus_calibration LABELS unit)
