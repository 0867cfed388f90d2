# zeus_interface: the IDL (compiled once, here) plus the Cyclone DDS plumbing both sides share:
# topic names, QoS per topic, the loopback-only default configuration, RAII readers/writers.

# case-sensitive: ROS 2 constant names (INT8, UINT8) clash with IDL 4 keywords otherwise.
# final extensibility: what rmw_cyclonedds uses for ROS 2 messages (plain XCDR1).
idlc_generate(TARGET zeus_interface_idl
  FILES idl/ros2_common.idl idl/sensor_msgs.idl idl/zeus_msgs.idl
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/idl
  FEATURES case-sensitive
  DEFAULT_EXTENSIBILITY final)

# idlc_generate gives an INTERFACE target whose .c files would be compiled into every consumer
# (duplicate symbols); compile them exactly once here, without our warning flags (generated).
add_library(zeus_interface_types STATIC)
target_link_libraries(zeus_interface_types PRIVATE zeus_interface_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(zeus_interface_types SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

zeus_library(NAME zeus_interface
  SOURCES src/dds_config.cpp src/qos.cpp src/names.cpp src/time.cpp src/endpoint.cpp src/topics.cpp
          src/text.cpp src/local_stop.cpp src/security.cpp src/security_log.cpp src/keys.cpp
          src/keys_documents.cpp src/openssl_util.cpp
  PUBLIC_LIBS zeus_interface_types zeus_hal_common CycloneDDS::ddsc
  PRIVATE_LIBS fmt::fmt OpenSSL::Crypto)
target_compile_definitions(zeus_interface PRIVATE
  ZEUS_DDS_SECURITY_PLUGIN_DIR="${ZEUS_DDS_SECURITY_PLUGIN_DIR}")
