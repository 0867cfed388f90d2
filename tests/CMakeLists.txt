# Tests mirror the source tree; labels: unit, integration, corpus, vm, slow. All of tests/ is the
# top layer. Shared support first (helpers, the independent envelope checker, the process bench),
# then the checks of the tree itself (the layers, the ./zeus script), then the tests of each layer,
# lowest first.
add_subdirectory(common)
add_subdirectory(envelope)
add_subdirectory(integration)
add_subdirectory(layers)
add_subdirectory(zeus_script)
add_subdirectory(dbc)
add_subdirectory(hal_common)
add_subdirectory(io)
add_subdirectory(hal_can)
add_subdirectory(gnss)
add_subdirectory(lidar)
add_subdirectory(camera)
add_subdirectory(sim_vehicle)
add_subdirectory(safety)
add_subdirectory(vehicle)
add_subdirectory(link)
add_subdirectory(zeusd)
add_subdirectory(zeusctl)
add_subdirectory(calibration)
add_subdirectory(vm)
