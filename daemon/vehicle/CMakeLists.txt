# zeus_vehicle_adapter: the safety-facing side of a vehicle profile. It loads the profile's
# limits, longitudinal split and hooks into the safety core's Limits (SafetyProfile), and
# implements the core's seams over the car's mapping (zeus_vehicle): the command encoder, its
# read-back for the TX decode check, and the feedback decoder into VehicleReport / RxEvent.
zeus_library(NAME zeus_vehicle_adapter
  SOURCES
    src/profile.cpp
    src/encoder.cpp
    src/decoder.cpp
    src/tx_decoder.cpp
  PUBLIC_LIBS zeus_vehicle zeus_safety zeus_dbc
  PRIVATE_LIBS zeus_hal_config yaml-cpp fmt::fmt)
