# The by-wire vehicle simulator: a library (ECU logic, car model, report scheduling, fault
# injection; no I/O) and the zeus-vehicle-sim executable (bus, control socket, state output).
zeus_library(NAME zeus_sim_vehicle
  SOURCES
    src/vehicle_model.cpp
    src/dbw_ecu.cpp
    src/simulator.cpp
    src/control_server.cpp
  PUBLIC_LIBS zeus_vehicle zeus_hal_can nlohmann_json::nlohmann_json
  PRIVATE_LIBS zeus_hal_common fmt::fmt)

zeus_executable(NAME zeus-vehicle-sim
  SOURCES src/main.cpp
  LIBS zeus_sim_vehicle zeus_hal_can zeus_hal_common CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json)
