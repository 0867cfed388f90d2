# zeus_vehicle: the car's hardware abstraction. A vehicle profile's DBC frame <-> physical
# quantity mapping (profile YAML, field codec, quantities), the side that drives the car
# (quantities -> command frames, report frames -> quantities) and the ECU-side codec the
# simulator uses. It knows nothing of the safety core: the profile's limits and hooks are
# loaded by daemon/vehicle (zeus_vehicle_adapter).
zeus_library(NAME zeus_vehicle
  SOURCES
    src/quantity.cpp
    src/field.cpp
    src/profile.cpp
    src/profile_reader.cpp
    src/message_index.cpp
    src/frames.cpp
    src/ecu.cpp
  PUBLIC_LIBS zeus_dbc zeus_vehicle_gear zeus_hal_config
  PRIVATE_LIBS yaml-cpp fmt::fmt)
target_compile_definitions(zeus_vehicle PRIVATE
  ZEUS_PROFILE_DIR="${PROJECT_SOURCE_DIR}/daemon/profiles")

# The gear vocabulary alone (gear.hpp), header only: the safety core uses it without linking
# the profile loader or yaml-cpp.
add_library(zeus_vehicle_gear INTERFACE)
zeus_public_headers(zeus_vehicle_gear ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(zeus_vehicle_gear INTERFACE cxx_std_20)
