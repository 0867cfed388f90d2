zeus_gtest(NAME test_gnss_unit
  SOURCES nmea_test.cpp oem7_test.cpp local_frame_health_test.cpp
  LIBS zeus_hal_gnss
  LABELS unit)
zeus_gtest(NAME test_gnss_corpus
  SOURCES gpsd_corpus_test.cpp oem7_corpus_test.cpp pynmeagps_corpus_test.cpp
  LIBS zeus_hal_gnss nlohmann_json::nlohmann_json
  LABELS corpus)
zeus_gtest(NAME test_gnss_cli_corpus
  SOURCES cli_corpus_test.cpp
  LIBS zeus_hal_gnss nlohmann_json::nlohmann_json
  LABELS corpus)
add_dependencies(test_gnss_cli_corpus zeus-gnss)
zeus_gtest(NAME test_gnss_cli
  SOURCES cli_test.cpp
  LIBS zeus_hal_gnss nlohmann_json::nlohmann_json
  LABELS integration)
add_dependencies(test_gnss_cli zeus-gnss)
zeus_gtest(NAME test_gnss_live
  SOURCES live_test.cpp
  LIBS zeus_hal_gnss
  LABELS integration
  TIMEOUT 60)
add_dependencies(test_gnss_live zeus-gnss-sim)
zeus_benchmark(NAME bench_gnss SOURCES ../bench/bench_gnss.cpp LIBS zeus_hal_gnss zeus_gnss_sim)
zeus_fuzzer(NAME fuzz_nmea SOURCES ../fuzz/fuzz_nmea.cpp LIBS zeus_hal_gnss)
zeus_fuzzer(NAME fuzz_oem7 SOURCES ../fuzz/fuzz_oem7.cpp LIBS zeus_hal_gnss)
