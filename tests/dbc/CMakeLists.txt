# DBC toolkit tests, benchmark and fuzzers (sources of the last two in tests/bench, tests/fuzz).
zeus_gtest(NAME zeus_dbc_unit_tests
  SOURCES parser_test.cpp codec_test.cpp property_test.cpp candump_test.cpp integrity_test.cpp
  LIBS zeus_dbc
  LABELS unit)

# Separate binary: it replaces the global operator new to count allocations.
zeus_gtest(NAME zeus_dbc_alloc_tests SOURCES alloc_test.cpp LIBS zeus_dbc zeus_test_counting_new LABELS unit)

zeus_gtest(NAME zeus_dbc_corpus_tests SOURCES corpus_test.cpp LIBS zeus_dbc LABELS corpus)

zeus_gtest(NAME zeus_dbc_cli_tests
  SOURCES cli_test.cpp
  LIBS zeus_test_common nlohmann_json::nlohmann_json
  LABELS integration)
add_dependencies(zeus_dbc_cli_tests zeus-dbc)

zeus_benchmark(NAME bench_dbc SOURCES ../bench/bench_dbc.cpp LIBS zeus_dbc)
zeus_fuzzer(NAME fuzz_dbc_parse SOURCES ../fuzz/fuzz_dbc_parse.cpp LIBS zeus_dbc)
zeus_fuzzer(NAME fuzz_candump SOURCES ../fuzz/fuzz_candump.cpp LIBS zeus_dbc)
