# zeus_vehicle: vehicle profiles (DBC + YAML mapping + limits + hooks), the profile's command
# encoder for the safety core and its read-back for the TX decode check, the feedback decoder,
# and the ECU-side codec the simulator uses.
zeus_library(NAME zeus_vehicle
  SOURCES
    src/quantity.cpp
    src/field.cpp
    src/profile.cpp
    src/encoder.cpp
    src/decoder.cpp
    src/ecu.cpp
    src/tx_decoder.cpp
  PUBLIC_LIBS zeus_dbc zeus_safety
  PRIVATE_LIBS yaml-cpp fmt::fmt)
target_compile_definitions(zeus_vehicle PRIVATE
  ZEUS_PROFILE_DIR="${PROJECT_SOURCE_DIR}/daemon/profiles")
