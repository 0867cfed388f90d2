# The reference autonomy's stages, each a pure library (time is an input; no I/O, clocks or
# threads), so each is tested alone and the process that wires them stays thin. common/ holds
# the types the stages hand each other (paths, speed profiles); the others depend on it only.
add_subdirectory(common)
add_subdirectory(control)
add_subdirectory(planning)
add_subdirectory(tracking)
add_subdirectory(perception)
add_subdirectory(localisation)
add_subdirectory(process)
