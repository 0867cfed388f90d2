# What `cmake --install` puts under the prefix and what CPack packs into .deb files:
#   dev     libraries (static), their public headers, the CMake package (zeusConfig.cmake,
#           its version file and the exported targets zeus::dbc, zeus::client, zeus::hal_can, ...)
#           and a pkg-config file per library (zeus-dbc.pc, zeus-client.pc, ...) -> libzeus-dev
#   daemon  zeusd, its systemd unit, the default configuration, the vehicle profiles and the
#           DBC they ship with -> zeus-daemon
#   tools   the command-line tools and simulators -> zeus-tools
# Everything a package needs is inside it: profiles and DBCs are installed under
# share/zeus/ with the same relative layout as in the tree, so their relative paths hold.
include(CMakePackageConfigHelpers)

# The libraries an outside project links. Everything they link from zeus is installed with
# them (the export set must be closed), found by walking their link interfaces.
set(ZEUS_PUBLIC_LIBRARIES
    zeus_dbc zeus_dbc_frame zeus_hal_common zeus_hal_uri zeus_hal_config zeus_hal_io
    zeus_hal_can zeus_hal_can_log zeus_hal_gnss zeus_hal_lidar zeus_vehicle zeus_interface
    zeus_safety zeus_client zeus_hal_mcap zeus_interface_record)

# The third-party packages those may need, by the imported target names they link.
set(ZEUS_DEPENDENCY_Threads::Threads "find_dependency(Threads)")
set(ZEUS_DEPENDENCY_fmt::fmt "find_dependency(fmt)")
set(ZEUS_DEPENDENCY_ZLIB::ZLIB "find_dependency(ZLIB)")
set(ZEUS_DEPENDENCY_OpenSSL::Crypto "find_dependency(OpenSSL 3 COMPONENTS Crypto)")
set(ZEUS_DEPENDENCY_yaml-cpp "find_dependency(yaml-cpp)")
set(ZEUS_DEPENDENCY_Eigen3::Eigen "find_dependency(Eigen3 3.4 NO_MODULE)")
set(ZEUS_DEPENDENCY_CycloneDDS::ddsc "find_dependency(CycloneDDS)")
set(ZEUS_DEPENDENCY_EXPAT::EXPAT "find_dependency(EXPAT)")
set(ZEUS_DEPENDENCY_spdlog::spdlog "find_dependency(spdlog)")
set(ZEUS_DEPENDENCY_nlohmann_json::nlohmann_json "find_dependency(nlohmann_json 3)")
set(ZEUS_DEPENDENCY_PkgConfig::PCAP
    "find_dependency(PkgConfig)\npkg_check_modules(PCAP REQUIRED IMPORTED_TARGET libpcap)")
set(ZEUS_DEPENDENCY_PkgConfig::ZSTD
    "find_dependency(PkgConfig)\npkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)")
set(ZEUS_DEPENDENCY_PkgConfig::LZ4
    "find_dependency(PkgConfig)\npkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)")

# zeus_collect_links(out_targets out_imported target...): the zeus targets reachable through
# link interfaces, and the imported (third-party) targets they name.
function(zeus_collect_links out_targets out_imported)
  set(pending ${ARGN})
  set(seen "")
  set(imported "")
  while(pending)
    list(POP_FRONT pending target)
    get_target_property(aliased ${target} ALIASED_TARGET)
    if(aliased)
      set(target ${aliased})
    endif()
    if(target IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${target})
    get_target_property(links ${target} INTERFACE_LINK_LIBRARIES)
    if(NOT links)
      set(links "")
    endif()
    foreach(link IN LISTS links)
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" link "${link}")
      if(NOT TARGET ${link})
        continue()  # a plain library path or a flag: nothing to export
      endif()
      get_target_property(is_imported ${link} IMPORTED)
      get_target_property(link_aliased ${link} ALIASED_TARGET)
      if(is_imported AND NOT link_aliased)
        list(APPEND imported ${link})
      else()
        list(APPEND pending ${link})
      endif()
    endforeach()
  endwhile()
  list(REMOVE_DUPLICATES imported)
  set(${out_targets} ${seen} PARENT_SCOPE)
  set(${out_imported} ${imported} PARENT_SCOPE)
endfunction()

zeus_collect_links(zeus_exported zeus_third_party ${ZEUS_PUBLIC_LIBRARIES})
set(ZEUS_FIND_DEPENDENCIES "")
foreach(dependency IN LISTS zeus_third_party)
  if(NOT DEFINED ZEUS_DEPENDENCY_${dependency})
    message(FATAL_ERROR "ZeusInstall: an installed library links ${dependency}; add how "
                        "zeusConfig.cmake finds it (ZEUS_DEPENDENCY_${dependency})")
  endif()
  string(APPEND ZEUS_FIND_DEPENDENCIES "${ZEUS_DEPENDENCY_${dependency}}\n")
endforeach()

foreach(target IN LISTS zeus_exported)
  string(REGEX REPLACE "^zeus_" "" export_name ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  get_target_property(header_dirs ${target} ZEUS_HEADER_DIRS)
  if(header_dirs)
    foreach(dir IN LISTS header_dirs)
      install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
    endforeach()
  endif()
  get_target_property(generated ${target} ZEUS_GENERATED_HEADERS)
  if(generated)
    install(FILES ${generated} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/zeus/idl COMPONENT dev)
  endif()
endforeach()
install(TARGETS ${zeus_exported} EXPORT zeusTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(ZEUS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/zeus)
install(EXPORT zeusTargets NAMESPACE zeus:: DESTINATION ${ZEUS_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/zeusConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/zeusConfig.cmake
                              INSTALL_DESTINATION ${ZEUS_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/zeusConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/zeusConfig.cmake ${CMAKE_BINARY_DIR}/zeusConfigVersion.cmake
        DESTINATION ${ZEUS_CMAKE_DIR} COMPONENT dev)

# pkg-config: one zeus-<name>.pc per installed library (zeus_hal_can -> zeus-hal-can), beside
# zeusConfig.cmake in the dev package, for builds that do not use CMake:
#   c++ -std=c++20 app.cpp $(pkg-config --cflags --libs zeus-client)
# The libraries are static, so everything each one links is in Requires/Libs (not .private):
# the zeus libraries by their .pc, the third-party ones by Debian's .pc names below. Each file
# finds the prefix from its own place (${pcfiledir}), so an unpacked or moved tree works too.
set(ZEUS_PKGCONFIG_Threads::Threads "-pthread")
set(ZEUS_PKGCONFIG_fmt::fmt "fmt")
set(ZEUS_PKGCONFIG_ZLIB::ZLIB "zlib")
set(ZEUS_PKGCONFIG_OpenSSL::Crypto "libcrypto")
set(ZEUS_PKGCONFIG_yaml-cpp "yaml-cpp")
set(ZEUS_PKGCONFIG_Eigen3::Eigen "eigen3")
set(ZEUS_PKGCONFIG_CycloneDDS::ddsc "CycloneDDS")
set(ZEUS_PKGCONFIG_EXPAT::EXPAT "expat")
set(ZEUS_PKGCONFIG_spdlog::spdlog "spdlog")
set(ZEUS_PKGCONFIG_nlohmann_json::nlohmann_json "nlohmann_json")
set(ZEUS_PKGCONFIG_PkgConfig::PCAP "libpcap")
set(ZEUS_PKGCONFIG_PkgConfig::ZSTD "libzstd")
set(ZEUS_PKGCONFIG_PkgConfig::LZ4 "liblz4")

function(zeus_pkgconfig_name target out)
  get_target_property(export_name ${target} EXPORT_NAME)
  string(REPLACE "_" "-" name "zeus-${export_name}")
  set(${out} ${name} PARENT_SCOPE)
endfunction()

file(RELATIVE_PATH zeus_pc_to_prefix ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig
     ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" zeus_pc_to_prefix "${zeus_pc_to_prefix}")
foreach(target IN LISTS zeus_exported)
  zeus_pkgconfig_name(${target} pc_name)
  get_target_property(export_name ${target} EXPORT_NAME)
  get_target_property(type ${target} TYPE)
  get_target_property(links ${target} INTERFACE_LINK_LIBRARIES)
  if(NOT links)
    set(links "")
  endif()
  set(requires "")
  set(libs "")
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    set(libs "-L\${libdir} -l${target}")
  endif()
  foreach(link IN LISTS links)
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" link "${link}")
    if(TARGET ${link})
      get_target_property(link_aliased ${link} ALIASED_TARGET)
      if(link_aliased)
        set(link ${link_aliased})
      endif()
      if(link IN_LIST zeus_exported)
        zeus_pkgconfig_name(${link} link_pc)
        list(APPEND requires ${link_pc})
      elseif(NOT DEFINED ZEUS_PKGCONFIG_${link})
        message(FATAL_ERROR "ZeusInstall: ${target} links ${link}; add its pkg-config name "
                            "(ZEUS_PKGCONFIG_${link})")
      elseif(ZEUS_PKGCONFIG_${link} MATCHES "^-")
        string(APPEND libs " ${ZEUS_PKGCONFIG_${link}}")
      else()
        list(APPEND requires ${ZEUS_PKGCONFIG_${link}})
      endif()
    elseif(link MATCHES "/lib([^/]+)\\.(so|a)$")
      string(APPEND libs " -l${CMAKE_MATCH_1}")  # a library found by path (GeographicLib)
    else()
      message(FATAL_ERROR "ZeusInstall: ${target} links '${link}', which pkg-config cannot say")
    endif()
  endforeach()
  set(cflags "-I\${includedir}")
  get_target_property(generated ${target} ZEUS_GENERATED_HEADERS)
  if(generated)
    string(APPEND cflags " -I\${includedir}/zeus/idl")
  endif()
  list(REMOVE_DUPLICATES requires)
  list(JOIN requires " " requires)
  file(WRITE ${CMAKE_BINARY_DIR}/pkgconfig/${pc_name}.pc
       "prefix=\${pcfiledir}/${zeus_pc_to_prefix}\n"
       "includedir=\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}\n"
       "libdir=\${prefix}/${CMAKE_INSTALL_LIBDIR}\n\n"
       "Name: ${pc_name}\n"
       "Description: zeus ${target} (find_package(zeus): zeus::${export_name})\n"
       "Version: ${PROJECT_VERSION}\n"
       "Requires: ${requires}\n"
       "Cflags: ${cflags}\n"
       "Libs: ${libs}\n")
  install(FILES ${CMAKE_BINARY_DIR}/pkgconfig/${pc_name}.pc
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)
endforeach()

# Programs: zeusd in the daemon package, the rest (tools, simulators) in the tools package.
# The README example and test programs are not installed.
get_property(zeus_programs GLOBAL PROPERTY ZEUS_EXECUTABLES)
foreach(program IN LISTS zeus_programs)
  get_target_property(program_dir ${program} SOURCE_DIR)
  file(RELATIVE_PATH program_rel ${PROJECT_SOURCE_DIR} ${program_dir})
  if(program STREQUAL "zeusd")
    install(TARGETS zeusd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT daemon)
  elseif(NOT program_rel MATCHES "^tests" AND NOT program MATCHES "example")
    install(TARGETS ${program} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)
  endif()
endforeach()

set(ZEUS_DATA_DIR ${CMAKE_INSTALL_DATADIR}/zeus)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/daemon/profiles DESTINATION ${ZEUS_DATA_DIR}/daemon
        COMPONENT daemon FILES_MATCHING PATTERN "*.yaml")
install(FILES ${PROJECT_SOURCE_DIR}/daemon/config/zeusd.yaml
        DESTINATION ${ZEUS_DATA_DIR}/daemon/config COMPONENT daemon)
install(FILES ${PROJECT_SOURCE_DIR}/dbc/zeus_dbw.dbc DESTINATION ${ZEUS_DATA_DIR}/dbc
        COMPONENT daemon)
install(FILES ${PROJECT_SOURCE_DIR}/daemon/systemd/zeusd.service
        DESTINATION lib/systemd/system COMPONENT daemon)
# The unit reads /etc/zeus/zeusd.yaml: the default configuration with the profile's installed
# path. /etc for a /usr prefix (what the package uses), <prefix>/etc otherwise, decided when
# installing, so `cmake --install --prefix DIR` never writes outside DIR.
set(ZEUS_CONFIG_SOURCE ${PROJECT_SOURCE_DIR}/daemon/config/zeusd.yaml)
string(CONFIGURE [[
  if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
    set(zeus_etc "$ENV{DESTDIR}/etc/zeus")
  else()
    set(zeus_etc "$ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}/etc/zeus")
  endif()
  file(READ "@ZEUS_CONFIG_SOURCE@" zeus_config)
  string(REPLACE "profile: ../profiles/zeus_dbw.yaml"
         "profile: ${CMAKE_INSTALL_PREFIX}/@ZEUS_DATA_DIR@/daemon/profiles/zeus_dbw.yaml"
         zeus_config "${zeus_config}")
  file(MAKE_DIRECTORY "${zeus_etc}")
  file(WRITE "${zeus_etc}/zeusd.yaml" "${zeus_config}")
  message(STATUS "Installing: ${zeus_etc}/zeusd.yaml")
]] zeus_etc_code @ONLY)
install(CODE "${zeus_etc_code}" COMPONENT daemon)

# CPack: one .deb per component. Dependencies are Debian's package names (shlibdeps works them
# out for the programs; the -dev package names what its CMake package finds).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME zeus)
set(CPACK_PACKAGE_VENDOR "zeus")
set(CPACK_PACKAGE_CONTACT "zeus maintainers <zeus@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
# The DEB generator stages with DESTDIR and this prefix, so the daemon's /etc/zeus/zeusd.yaml
# lands in /etc and names the profile by its installed path.
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL dev daemon tools)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME libzeus-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
    "cyclonedds-dev, libyaml-cpp-dev, libfmt-dev, libexpat1-dev, libpcap-dev, pkg-config, libgeographiclib-dev, zlib1g-dev, libzstd-dev, liblz4-dev, libssl-dev, nlohmann-json3-dev")
set(CPACK_DEBIAN_DAEMON_PACKAGE_NAME zeus-daemon)
set(CPACK_DEBIAN_DAEMON_PACKAGE_SECTION misc)
file(WRITE ${CMAKE_BINARY_DIR}/cpack/daemon/conffiles "/etc/zeus/zeusd.yaml\n")
set(CPACK_DEBIAN_DAEMON_PACKAGE_CONTROL_EXTRA ${CMAKE_BINARY_DIR}/cpack/daemon/conffiles)
set(CPACK_DEBIAN_TOOLS_PACKAGE_NAME zeus-tools)
set(CPACK_DEBIAN_TOOLS_PACKAGE_SECTION utils)
set(CPACK_COMPONENT_DEV_DESCRIPTION "zeus libraries, headers and CMake package (find_package(zeus))")
set(CPACK_COMPONENT_DAEMON_DESCRIPTION "zeusd, the zeus safety daemon, with its systemd unit")
set(CPACK_COMPONENT_TOOLS_DESCRIPTION "zeus command-line tools and device simulators")
include(CPack)
