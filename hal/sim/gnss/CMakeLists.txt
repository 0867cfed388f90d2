# Simulated GNSS receiver: trajectories and an emitter built only on hal/gnss's encoders,
# and the zeus-gnss-sim program serving them over TCP or a pty.
zeus_library(NAME zeus_gnss_sim
  SOURCES src/trajectory.cpp src/emitter.cpp
  PUBLIC_LIBS zeus_hal_gnss)
zeus_executable(NAME zeus-gnss-sim
  SOURCES src/main.cpp
  LIBS zeus_gnss_sim zeus_hal_io CLI11::CLI11 spdlog::spdlog)
