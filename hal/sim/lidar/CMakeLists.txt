# Simulated Velodyne: synthetic scene, ray casting, the driver's own encoder; zeus-lidar-sim.
zeus_library(NAME zeus_sim_lidar
  SOURCES src/scene.cpp src/velodyne_simulator.cpp
  PUBLIC_LIBS zeus_hal_lidar)
zeus_executable(NAME zeus-lidar-sim
  SOURCES src/main.cpp
  LIBS zeus_sim_lidar zeus_hal_io CLI11::CLI11 spdlog::spdlog)
