# Simulated devices speaking the real wire formats (CAN, NMEA/OEM7, Velodyne UDP, camera
# streams). They use only the layers below them: the DBC toolkit, hal/common and the devices'
# own codecs (the car's profile mapping: hal/vehicle), so a simulator and the driver it talks
# to share one definition of the wire.
add_subdirectory(vehicle)
add_subdirectory(gnss)
add_subdirectory(lidar)
add_subdirectory(camera)
# The world the sensors see (map, actors, LIDAR and camera rendering), after the devices it
# renders for.
add_subdirectory(world)
