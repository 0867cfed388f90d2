# One interface per device kind, each with backends picked by a URI-like string. In layer
# order (docs/ARCHITECTURE.md, "Layers"): common, then the devices (the car itself: vehicle, the
# profile's frame <-> quantity mapping) and the DDS wire contract (interface: IDL, Cyclone
# configuration, QoS, topic names), then the simulated devices.
add_subdirectory(common)
add_subdirectory(io)
add_subdirectory(can)
add_subdirectory(gnss)
add_subdirectory(lidar)
add_subdirectory(camera)
add_subdirectory(vehicle)
add_subdirectory(interface)
add_subdirectory(sim)
