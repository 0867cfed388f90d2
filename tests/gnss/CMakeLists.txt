zeus_gtest(NAME zeus_gnss_unit_tests
  SOURCES nmea_test.cpp oem7_test.cpp local_frame_health_test.cpp
  LIBS zeus_hal_gnss
  LABELS unit)
zeus_gtest(NAME zeus_gnss_corpus_tests
  SOURCES gpsd_corpus_test.cpp oem7_corpus_test.cpp pynmeagps_corpus_test.cpp
  LIBS zeus_hal_gnss nlohmann_json::nlohmann_json
  LABELS corpus)
zeus_gtest(NAME zeus_gnss_cli_corpus_tests
  SOURCES cli_corpus_test.cpp
  LIBS zeus_hal_gnss zeus_test_common nlohmann_json::nlohmann_json
  LABELS corpus)
add_dependencies(zeus_gnss_cli_corpus_tests zeus-gnss)
zeus_gtest(NAME zeus_gnss_cli_tests
  SOURCES cli_test.cpp
  LIBS zeus_hal_gnss zeus_test_common nlohmann_json::nlohmann_json
  LABELS integration)
add_dependencies(zeus_gnss_cli_tests zeus-gnss)
zeus_gtest(NAME zeus_gnss_live_tests
  SOURCES live_test.cpp
  LIBS zeus_hal_gnss
  LABELS integration
  TIMEOUT 60)
add_dependencies(zeus_gnss_live_tests zeus-gnss-sim)
zeus_benchmark(NAME bench_gnss SOURCES ../bench/bench_gnss.cpp LIBS zeus_hal_gnss zeus_gnss_sim)
zeus_fuzzer(NAME fuzz_nmea SOURCES ../fuzz/fuzz_nmea.cpp LIBS zeus_hal_gnss)
zeus_fuzzer(NAME fuzz_oem7 SOURCES ../fuzz/fuzz_oem7.cpp LIBS zeus_hal_gnss)
