# The world simulator's core: the OSM map, world geometry and actors, and the sensors rendered
# from it (LIDAR ray casting, camera projection, GNSS error model) through hal's own encoders.
zeus_library(NAME zeus_sim_world
  SOURCES src/geometry.cpp src/map_geometry.cpp src/map_osm.cpp src/scene.cpp src/world.cpp
          src/lidar_renderer.cpp src/camera_renderer.cpp
  PUBLIC_LIBS zeus_hal_gnss zeus_hal_lidar zeus_sim_lidar zeus::opencv
  PRIVATE_LIBS zeus::osmium)
