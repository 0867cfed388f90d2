# zeus_link: the daemon side of the autonomy link. The command authority and the wire ->
# safety-core adapter are pure (zeus_link_authority, no DDS); daemon_link wires them to DDS:
# LinkEndpoints (participant, readers, writers), LinkInbox (request handling, no DDS) and the
# supervisor status sample.

# zeus_link_codes (header only): the safety core's enums <-> their wire codes, for both ends of
# the link (zeusd here, and the client library).
add_library(zeus_link_codes INTERFACE)
zeus_public_headers(zeus_link_codes ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(zeus_link_codes INTERFACE zeus_interface zeus_safety)

zeus_library(NAME zeus_link_authority
  SOURCES src/command_authority.cpp src/command_adapter.cpp src/request_queue.cpp
  PUBLIC_LIBS zeus_link_codes zeus_interface zeus_safety zeus_dbc_frame
  PRIVATE_LIBS fmt::fmt)

zeus_library(NAME zeus_link
  SOURCES src/daemon_link.cpp src/link_endpoints.cpp src/link_event_queue.cpp src/link_inbox.cpp
          src/supervisor_status.cpp
  PUBLIC_LIBS zeus_link_authority zeus_interface zeus_hal_common zeus_safety
  PRIVATE_LIBS fmt::fmt)
