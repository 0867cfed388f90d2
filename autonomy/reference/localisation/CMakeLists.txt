# Localisation: GNSS fixes in the map's ENU frame fused with the vehicle's speed and steering
# between fixes, with the estimate's own health (jumps refused, staleness).
zeus_library(NAME zeus_reference_localisation
  SOURCES src/localiser.cpp
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS fmt::fmt)
