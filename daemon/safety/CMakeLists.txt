# zeus_safety: the pure safety core (no I/O, no clocks, no threads). It sees only three value
# types from elsewhere: dbc::CanFrame (header-only zeus_dbc_frame: the DBC library's parsers and
# file I/O are deliberately not linked), hal::DriverHealth (header-only zeus_hal_common) and
# vehicle::Gear with two limits' defaults (header-only zeus_vehicle_vocabulary: not the profile
# loader).
zeus_library(NAME zeus_safety
  SOURCES
    src/core.cpp
    src/envelope.cpp
    src/frame_check.cpp
    src/limit_table.cpp
    src/limits.cpp
    src/rx_checks.cpp
    src/steer_torque.cpp
    src/strings.cpp
    src/transitions.cpp
    src/validate.cpp
  PUBLIC_LIBS zeus_dbc_frame zeus_hal_common zeus_vehicle_vocabulary)
