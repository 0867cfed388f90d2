# CAN HAL: the CanBus interface with its socketcan and vbus backends (zeus_hal_can), candump
# record/replay (zeus_hal_can_log) and the zeus-can CLI.
# The bus needs only the CanFrame value type from dbc/ (header-only zeus_dbc_frame), not the
# DBC toolkit itself, so a bus can be opened by programs that never parse a DBC.
zeus_library(NAME zeus_hal_can
  SOURCES
    src/can_bus.cpp
    src/bus_base.cpp
    src/error_frame.cpp
    src/open_bus.cpp
    src/socketcan_codec.cpp
    src/socketcan_bus.cpp
    src/vbus_wire.cpp
    src/vbus_bus.cpp
  PUBLIC_LIBS zeus_dbc_frame zeus_hal_common
  PRIVATE_LIBS zeus_hal_uri fmt::fmt)

zeus_library(NAME zeus_hal_can_log SOURCES src/bus_log.cpp PUBLIC_LIBS zeus_hal_can zeus_dbc)

zeus_executable(NAME zeus-can SOURCES tools/zeus_can_main.cpp
  LIBS zeus_hal_can_log CLI11::CLI11 fmt::fmt)
