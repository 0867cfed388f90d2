# Planning: the route on the road graph (A* over lanes of the map zeus-sim loads, read by
# hal/sim/world's loader), the local path smoothed, the speed limits along it, and the speed
# along it (constant-acceleration pieces between control points).
zeus_library(NAME zeus_reference_planning
  SOURCES src/speed_envelope.cpp src/velocity_planner.cpp src/route_planner.cpp
          src/path_smoother.cpp src/speed_limits.cpp
  PUBLIC_LIBS zeus_reference_common zeus_sim_world
  PRIVATE_LIBS fmt::fmt)
