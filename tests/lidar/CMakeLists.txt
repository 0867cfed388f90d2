zeus_gtest(NAME zeus_lidar_corpus_tests SOURCES corpus_test.cpp LIBS zeus_hal_lidar LABELS corpus)
