# interface/ (IDL, DDS config) and client/ are what an outside stack links;
# the rest is the reference autonomy pipeline and the manual CLI.
foreach(part interface client zeusctl perception planning control app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
