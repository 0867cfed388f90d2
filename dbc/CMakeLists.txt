# DBC toolkit: model, parser, writer, codec, counters/checksums, candump I/O (standard library
# only). Its CLI, zeus-dbc, is the component dbc/tools, a layer above (it uses hal/common).

# zeus_dbc_frame: the CanFrame value type and Result<T>, zeus's one result type (header only,
# their own include root), for code that carries frames or returns results without parsing a
# DBC: the CAN HAL and the safety core.
add_library(zeus_dbc_frame INTERFACE)
zeus_public_headers(zeus_dbc_frame ${CMAKE_CURRENT_SOURCE_DIR}/frame/include)
target_compile_features(zeus_dbc_frame INTERFACE cxx_std_20)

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
    src/writer.cpp
  PUBLIC_LIBS zeus_dbc_frame)
