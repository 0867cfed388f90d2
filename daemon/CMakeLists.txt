# safety/ is the pure core (no I/O, no clocks); zeusd/ wires it to the hal and DDS.
add_subdirectory(safety)
add_subdirectory(vehicle)
add_subdirectory(link)
add_subdirectory(zeusd)
