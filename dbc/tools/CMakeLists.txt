# zeus-dbc: the DBC toolkit's command line, a tool above the library (layer 3: it shows
# progress with hal/common's Progress and has the shape of every tool, zeus_hal_cli).
zeus_executable(NAME zeus-dbc
  SOURCES zeus_dbc_main.cpp format.cpp
  LIBS zeus_dbc zeus_hal_common zeus_hal_cli nlohmann_json::nlohmann_json)
