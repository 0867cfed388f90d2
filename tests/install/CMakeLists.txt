# The installation as an outside project sees it (labels install, slow): `cmake --install` into
# a scratch prefix and the .deb packages unpacked into a scratch root, each with an out-of-tree
# find_package(zeus) project built and run against it (install_test.cmake says how).
foreach(mode prefix deb)
  add_test(NAME Install.${mode}
           COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                   -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${mode}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
  set_tests_properties(Install.${mode} PROPERTIES LABELS "install;slow" TIMEOUT 900
                       PROCESSORS 2 RESOURCE_LOCK zeus_install)
endforeach()
