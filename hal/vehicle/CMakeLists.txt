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
  PUBLIC_LIBS zeus_dbc zeus_vehicle_vocabulary zeus_hal_config
  PRIVATE_LIBS yaml-cpp fmt::fmt)
target_compile_definitions(zeus_vehicle PRIVATE
  ZEUS_PROFILE_DIR="${PROJECT_SOURCE_DIR}/daemon/profiles")

# The vocabulary the safety core shares with the car, header only and in its own include root
# (vocabulary/include: gear.hpp, the gear; ecu_defaults.hpp, two limits' defaults), so the
# core uses it without linking, or seeing the headers of, the profile loader and yaml-cpp.
add_library(zeus_vehicle_vocabulary INTERFACE)
zeus_public_headers(zeus_vehicle_vocabulary ${CMAKE_CURRENT_SOURCE_DIR}/vocabulary/include)
target_compile_features(zeus_vehicle_vocabulary INTERFACE cxx_std_20)
