# zeus-dbc: the DBC toolkit's command line, a tool above the library (layer 3: it shows
# progress with hal/common's Progress, as zeus-gnss does).
zeus_executable(NAME zeus-dbc
  SOURCES zeus_dbc_main.cpp format.cpp
  LIBS zeus_dbc zeus_hal_common CLI11::CLI11 nlohmann_json::nlohmann_json)
