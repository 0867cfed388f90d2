# World simulator: map, geometry, actors and sensors against analytic values.
zeus_gtest(NAME zeus_sim_world_unit_tests
  SOURCES map_test.cpp
  LIBS zeus_sim_world LABELS unit)
