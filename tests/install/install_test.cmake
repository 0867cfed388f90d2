# The installed zeus as an outside team gets it, run by ctest (labels install, slow):
#   -DMODE=prefix  `cmake --install` into a scratch prefix, then an out-of-tree project
#                  (consumer/) finds it with find_package(zeus), builds and runs against it, and
#                  its check is built again with `pkg-config --cflags --libs` alone.
#   -DMODE=deb     CPack builds the .deb packages; each is unpacked with `dpkg-deb -x` into a
#                  scratch root (never installed into this machine's dpkg database), zeusd and
#                  the tools run from there, and the same consumer builds against that root
#                  (with CMake and with pkg-config).
# Both fail naming the step and its output.
foreach(var MODE BUILD_DIR SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "install_test.cmake: -D${var}=... is required")
  endif()
endforeach()

function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${step} failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}${err}" PARENT_SCOPE)
endfunction()

function(expect_in text what step)
  string(FIND "${text}" "${what}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${step}: expected '${what}' in:\n${text}")
  endif()
endfunction()

function(build_consumer prefix share)
  set(consumer_build ${WORK_DIR}/consumer-build)
  file(REMOVE_RECURSE ${consumer_build})
  run("configuring the consumer against ${prefix}" ${CMAKE_COMMAND}
      -S ${SOURCE_DIR}/tests/install/consumer -B ${consumer_build}
      -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON
      -DZEUS_EXAMPLE_SOURCE=${SOURCE_DIR}/autonomy/client/examples/sine.cpp)
  run("building the consumer" ${CMAKE_COMMAND} --build ${consumer_build} -j2)
  run("running the consumer's check" ${consumer_build}/zeus-consumer-check ${share})
  expect_in("${last_output}" "profile zeus_dbw:" "the consumer's check")
  expect_in("${last_output}" "DBC ${share}/daemon/profiles/../../dbc/zeus_dbw.dbc"
            "the consumer's check (the profile's DBC is the installed one)")
  expect_in("${last_output}" "zeus consumer: ok" "the consumer's check")
  message(STATUS "consumer against ${prefix}:\n${last_output}")
endfunction()

# The consumer's check compiled by hand with what the installed pkg-config files say (the
# system's .pc files for the third-party libraries they require).
function(build_with_pkgconfig prefix share)
  find_program(cxx NAMES c++ g++ REQUIRED)
  set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
  set(modules zeus-vehicle zeus-dbc zeus-client zeus-hal-can)
  run("pkg-config --cflags --libs ${modules}" pkg-config --cflags --libs ${modules})
  string(STRIP "${last_output}" flags)
  expect_in("${flags}" "-I${prefix}/lib/pkgconfig/../../include" "pkg-config --cflags")
  expect_in("${flags}" "-lzeus_client" "pkg-config --libs")
  separate_arguments(flags UNIX_COMMAND "${flags}")
  run("building the check with pkg-config's flags" ${cxx} -std=c++20
      ${SOURCE_DIR}/tests/install/consumer/check.cpp ${flags} -o ${WORK_DIR}/check-pkgconfig)
  run("running the pkg-config build of the check" ${WORK_DIR}/check-pkgconfig ${share})
  expect_in("${last_output}" "zeus consumer: ok" "the pkg-config build of the check")
  message(STATUS "pkg-config build against ${prefix}:\n${last_output}")
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

if(MODE STREQUAL "prefix")
  set(prefix ${WORK_DIR}/prefix)
  run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
  foreach(file lib/cmake/zeus/zeusConfig.cmake lib/cmake/zeus/zeusConfigVersion.cmake
               lib/cmake/zeus/zeusTargets.cmake include/zeus/dbc/parser.hpp
               include/zeus/client/client.hpp include/zeus/idl/zeus_msgs.h lib/libzeus_dbc.a
               bin/zeusd bin/zeus-dbc bin/zeus-lidar bin/zeusctl etc/zeus/zeusd.yaml
               share/zeus/daemon/profiles/gm_global_a.yaml share/zeus/dbc/zeus_dbw.dbc
               lib/systemd/system/zeusd.service lib/pkgconfig/zeus-client.pc
               lib/pkgconfig/zeus-interface-record.pc)
    if(NOT EXISTS ${prefix}/${file})
      message(FATAL_ERROR "cmake --install: ${prefix}/${file} is missing")
    endif()
  endforeach()
  file(READ ${prefix}/etc/zeus/zeusd.yaml config)
  expect_in("${config}" "profile: ${prefix}/share/zeus/daemon/profiles/zeus_dbw.yaml"
            "the installed configuration")
  build_consumer(${prefix} ${prefix}/share/zeus)
  build_with_pkgconfig(${prefix} ${prefix}/share/zeus)
elseif(MODE STREQUAL "deb")
  set(debs ${WORK_DIR}/debs)
  run("cpack" cpack -G DEB --config ${BUILD_DIR}/CPackConfig.cmake -B ${debs})
  file(GLOB packages ${debs}/*.deb)
  set(root ${WORK_DIR}/root)
  set(names "")
  foreach(package IN LISTS packages)
    run("dpkg-deb --field" dpkg-deb --field ${package} Package)
    string(STRIP "${last_output}" name)
    list(APPEND names ${name})
    run("dpkg-deb -x ${package}" dpkg-deb -x ${package} ${root})
  endforeach()
  list(SORT names)
  if(NOT names STREQUAL "libzeus-dev;zeus-daemon;zeus-tools")
    message(FATAL_ERROR "cpack: expected libzeus-dev, zeus-daemon and zeus-tools, got '${names}'")
  endif()
  run("dpkg-deb -e zeus-daemon" dpkg-deb -e ${debs}/zeus-daemon_${VERSION}_amd64.deb
      ${WORK_DIR}/daemon-control)
  file(READ ${WORK_DIR}/daemon-control/conffiles conffiles)
  expect_in("${conffiles}" "/etc/zeus/zeusd.yaml" "zeus-daemon's conffiles")
  foreach(file usr/bin/zeusd usr/lib/systemd/system/zeusd.service etc/zeus/zeusd.yaml
               usr/share/zeus/daemon/profiles/zeus_dbw.yaml usr/bin/zeus-dbc usr/bin/zeusctl
               usr/lib/cmake/zeus/zeusConfig.cmake usr/include/zeus/client/client.hpp
               usr/lib/pkgconfig/zeus-dbc.pc)
    if(NOT EXISTS ${root}/${file})
      message(FATAL_ERROR "the packages hold no ${file}")
    endif()
  endforeach()
  file(READ ${root}/etc/zeus/zeusd.yaml config)
  expect_in("${config}" "profile: /usr/share/zeus/daemon/profiles/zeus_dbw.yaml"
            "the packaged configuration")
  run("zeusd --version from the unpacked root" ${root}/usr/bin/zeusd --version)
  expect_in("${last_output}" "zeusd ${VERSION}" "zeusd --version")
  foreach(tool zeus-dbc zeus-gnss zeus-lidar zeus-can zeusctl)
    run("${tool} --help from the unpacked root" ${root}/usr/bin/${tool} --help)
  endforeach()
  build_consumer(${root}/usr ${root}/usr/share/zeus)
  build_with_pkgconfig(${root}/usr ${root}/usr/share/zeus)
else()
  message(FATAL_ERROR "install_test.cmake: MODE must be prefix or deb, not '${MODE}'")
endif()
file(REMOVE_RECURSE ${WORK_DIR})
