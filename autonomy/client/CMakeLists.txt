# zeus_client: the library an autonomy stack links (DDS participant, heartbeat, commands,
# requests with replies, state/status/sensor subscriptions).
zeus_library(NAME zeus_client
  SOURCES src/client.cpp
  PUBLIC_LIBS zeus_interface zeus_safety Threads::Threads
  PRIVATE_LIBS zeus_link_codes)

# The README example: arm, engage, steer a sine wave (kept under 30 lines).
zeus_executable(NAME zeus-example-sine SOURCES examples/sine.cpp LIBS zeus_client)
