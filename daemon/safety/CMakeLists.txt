# zeus_safety: the pure safety core (no I/O, no clocks, no threads). Depends on the CAN frame
# value type and the driver-health value type only.
zeus_library(NAME zeus_safety
  SOURCES
    src/core.cpp
    src/envelope.cpp
    src/limits.cpp
    src/rx_checks.cpp
    src/strings.cpp
    src/transitions.cpp
    src/validate.cpp
  PUBLIC_LIBS zeus_dbc zeus_hal_common)
