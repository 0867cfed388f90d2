# One interface per device kind, each with backends picked by a URI-like string.
foreach(kind common io can gnss lidar camera vehicle sim)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${kind}/CMakeLists.txt)
    add_subdirectory(${kind})
  endif()
endforeach()
