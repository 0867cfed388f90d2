# safety/ is the pure core (no I/O, no clocks); vehicle/ fits a car's profile to it; zeusd/
# wires it to the hal and DDS.
foreach(part safety vehicle link zeusd)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
