# LIDAR tests: unit (codec, calibration, decoder, time, scanner, the PCL conversions), corpus
# (public captures and calibrations), integration (the driver reading zeus-lidar-sim over loopback).
zeus_gtest(NAME zeus_lidar_unit_tests
  SOURCES packet_test.cpp calibration_unit_test.cpp decoder_test.cpp decoder_reference_test.cpp
          reference_decoder.cpp time_test.cpp scanner_test.cpp source_uri_test.cpp
          pcap_replay_test.cpp
  LIBS zeus_hal_lidar zeus_sim_lidar zeus_test_common PkgConfig::PCAP LABELS unit)
zeus_gtest(NAME zeus_lidar_pcl_tests SOURCES pcl_conversion_test.cpp
  LIBS zeus_hal_lidar_pcl LABELS unit)
zeus_gtest(NAME zeus_lidar_corpus_tests
  SOURCES corpus_test.cpp calibration_test.cpp sim_roundtrip_test.cpp
  LIBS zeus_hal_lidar zeus_sim_lidar LABELS corpus)
zeus_gtest(NAME zeus_lidar_live_tests SOURCES live_test.cpp
  LIBS zeus_hal_lidar zeus_hal_io LABELS integration TIMEOUT 60)
add_dependencies(zeus_lidar_live_tests zeus-lidar-sim)

zeus_fuzzer(NAME fuzz_velodyne SOURCES ../fuzz/fuzz_velodyne.cpp LIBS zeus_hal_lidar)
zeus_fuzzer(NAME fuzz_velodyne_calibration SOURCES ../fuzz/fuzz_velodyne_calibration.cpp
  LIBS zeus_hal_lidar)
zeus_benchmark(NAME bench_lidar SOURCES ../bench/bench_lidar.cpp reference_decoder.cpp
  LIBS zeus_sim_lidar)
