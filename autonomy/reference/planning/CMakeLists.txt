# Planning: the route on the road graph (A* over lanes), the local path smoothed, and the speed
# along it (constant-acceleration pieces between control points).
zeus_library(NAME zeus_reference_planning
  SOURCES src/speed_envelope.cpp src/velocity_planner.cpp
  PUBLIC_LIBS zeus_reference_common)
