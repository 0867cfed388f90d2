# Simulated devices speaking the real wire formats (CAN, NMEA/OEM7, Velodyne UDP, camera
# streams). They use only the hal below them (the car's profile mapping: hal/vehicle).
foreach(device vehicle gnss lidar camera world)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${device}/CMakeLists.txt)
    add_subdirectory(${device})
  endif()
endforeach()
