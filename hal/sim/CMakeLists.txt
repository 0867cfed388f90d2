# Simulated devices speaking the real wire formats (CAN, NMEA/OEM7, Velodyne UDP, camera
# streams). They sit at the top layer: they may use the daemon's vehicle profiles.
foreach(device vehicle gnss lidar camera world)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${device}/CMakeLists.txt)
    add_subdirectory(${device})
  endif()
endforeach()
