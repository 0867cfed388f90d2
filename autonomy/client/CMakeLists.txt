# zeus_client: the library an autonomy stack links (DDS participant, heartbeat, commands,
# requests with replies, state/status/sensor subscriptions).
zeus_library(NAME zeus_client
  SOURCES src/client.cpp
  PUBLIC_LIBS zeus_interface zeus_safety Threads::Threads
  PRIVATE_LIBS zeus_link_codes)

# Routes of lat/lon waypoints in a local ENU frame (GeographicLib), for followers and the bench.
zeus_library(NAME zeus_client_route
  SOURCES src/route.cpp
  PUBLIC_LIBS zeus::geographiclib
  PRIVATE_LIBS zeus_hal_config)

# The README example: arm, engage, steer a sine wave (kept under 30 lines).
zeus_executable(NAME zeus-example-sine SOURCES examples/sine.cpp LIBS zeus_client)
# The bench's default client: pure pursuit and a speed PI loop along a route.
zeus_executable(NAME zeus-example-route-follower SOURCES examples/route_follower.cpp
  LIBS zeus_client zeus_client_route zeus_hal_config CLI11::CLI11)
