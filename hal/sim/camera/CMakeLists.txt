# Simulated camera: synthetic moving scene served as MJPEG over HTTP on loopback.
zeus_library(NAME zeus_sim_camera SOURCES src/synthetic_scene.cpp src/mjpeg_server.cpp PUBLIC_LIBS zeus::opencv
  PRIVATE_LIBS zeus_hal_common)
zeus_executable(NAME zeus-camera-sim SOURCES src/main.cpp
  LIBS zeus_sim_camera CLI11::CLI11 spdlog::spdlog)
