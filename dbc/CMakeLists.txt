# DBC toolkit: model, parser, writer, codec, counters/checksums, candump I/O (standard library
# only) and the zeus-dbc CLI.
zeus_library(NAME zeus_dbc
  SOURCES
    src/candump.cpp
    src/codec.cpp
    src/encoding.cpp
    src/text_file.cpp
    src/integrity.cpp
    src/model.cpp
    src/parser.cpp
    src/overlap_check.cpp
    src/parser_finish.cpp
    src/writer.cpp)

zeus_executable(NAME zeus-dbc
  SOURCES tools/zeus_dbc_main.cpp tools/format.cpp
  LIBS zeus_dbc CLI11::CLI11 nlohmann_json::nlohmann_json)
