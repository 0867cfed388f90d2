# safety/ is the pure core (no I/O, no clocks); vehicle/ fits a car's profile to it; zeusd/
# wires it to the hal and DDS.
add_subdirectory(safety)
add_subdirectory(vehicle)
add_subdirectory(link)
add_subdirectory(zeusd)
