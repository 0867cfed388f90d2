# The world simulator's core: the OSM map, world geometry and actors, the sensors rendered
# from it (LIDAR ray casting, camera projection, GNSS solution model) through hal's own
# encoders, scenarios, the run of one (the car's ECU and model in the world) and its judge.
zeus_library(NAME zeus_sim_world
  SOURCES src/geometry.cpp src/map_geometry.cpp src/map_osm.cpp src/scene.cpp src/world.cpp
          src/lidar_renderer.cpp src/camera_renderer.cpp src/scenario.cpp src/rig.cpp
          src/gnss_model.cpp src/judge.cpp src/session.cpp src/sensor_suite.cpp
  PUBLIC_LIBS zeus_hal_common zeus_hal_gnss zeus_hal_lidar zeus_sim_lidar zeus_sim_vehicle
              zeus_gnss_sim zeus_hal_config zeus::opencv
  PRIVATE_LIBS zeus::osmium fmt::fmt nlohmann_json::nlohmann_json)

# zeus-sim: one process behind every simulated device (docs/sim.md).
zeus_executable(NAME zeus-sim
  SOURCES src/zeus_sim_main.cpp src/ground_truth.cpp
  LIBS zeus_sim_world zeus_sim_camera zeus_sim_vehicle zeus_hal_can zeus_hal_io zeus_interface
       CLI11::CLI11 spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json)
