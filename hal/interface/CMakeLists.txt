# zeus_interface: the IDL (compiled once, here) plus the Cyclone DDS plumbing both sides share:
# topic names, QoS per topic, the loopback-only default configuration, RAII readers/writers.

# case-sensitive: ROS 2 constant names (INT8, UINT8) clash with IDL 4 keywords otherwise.
# final extensibility: what rmw_cyclonedds uses for ROS 2 messages (plain XCDR1).
idlc_generate(TARGET zeus_interface_idl
  FILES idl/ros2_common.idl idl/sensor_msgs.idl idl/zeus_msgs.idl idl/tf2_msgs.idl
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/idl
  FEATURES case-sensitive
  DEFAULT_EXTENSIBILITY final)

# idlc_generate gives an INTERFACE target whose .c files would be compiled into every consumer
# (duplicate symbols); compile them exactly once here, without our warning flags (generated).
# Its sources are taken from the generator's target rather than linking it, so the installed
# library does not name a build-tree target.
add_library(zeus_interface_types STATIC)
get_target_property(zeus_idl_sources zeus_interface_idl INTERFACE_SOURCES)
target_sources(zeus_interface_types PRIVATE ${zeus_idl_sources})
add_dependencies(zeus_interface_types zeus_interface_idl)
target_link_libraries(zeus_interface_types PUBLIC CycloneDDS::ddsc)
target_include_directories(zeus_interface_types SYSTEM PUBLIC
                           $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/zeus/idl>)
# The generated C headers (ros2_common.h, sensor_msgs.h, zeus_msgs.h, tf2_msgs.h), installed
# with it.
set_property(TARGET zeus_interface_types PROPERTY ZEUS_GENERATED_HEADERS
             ${CMAKE_CURRENT_BINARY_DIR}/ros2_common.h ${CMAKE_CURRENT_BINARY_DIR}/sensor_msgs.h
             ${CMAKE_CURRENT_BINARY_DIR}/zeus_msgs.h ${CMAKE_CURRENT_BINARY_DIR}/tf2_msgs.h)

zeus_library(NAME zeus_interface
  SOURCES src/dds_config.cpp src/qos.cpp src/names.cpp src/time.cpp src/endpoint.cpp src/topics.cpp
          src/text.cpp src/local_stop.cpp src/security.cpp src/security_log.cpp src/keys.cpp
          src/keys_documents.cpp src/openssl_util.cpp src/transforms.cpp
  PUBLIC_LIBS zeus_interface_types zeus_hal_common CycloneDDS::ddsc
  PRIVATE_LIBS fmt::fmt OpenSSL::Crypto Eigen3::Eigen)
target_compile_definitions(zeus_interface PRIVATE
  ZEUS_DDS_SECURITY_PLUGIN_DIR="${ZEUS_DDS_SECURITY_PLUGIN_DIR}")

# The MCAP recorder of the domain's rt/ topics (ROS 2 schemas, CDR as sent) and CAN frames,
# and zeus-record, the standalone recorder (a listener on the CAN buses it is given).
zeus_library(NAME zeus_interface_record
  SOURCES src/ros2_schemas.cpp src/recorder.cpp
  PUBLIC_LIBS zeus_interface zeus_hal_mcap zeus_dbc_frame
  PRIVATE_LIBS fmt::fmt nlohmann_json::nlohmann_json)
zeus_executable(NAME zeus-record SOURCES tools/zeus_record_main.cpp
  LIBS zeus_interface_record zeus_hal_can zeus_hal_cli)
