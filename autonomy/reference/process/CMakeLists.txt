# zeus-autonomy: the stages wired onto zeus_client (docs/autonomy.md, "The process"). What it
# knows before moving (the mission: scenario, map, rig, route, stops on it) and the camera's
# signal reading are a library of their own, so they are tested without processes.
zeus_library(NAME zeus_reference_mission
  SOURCES src/mission.cpp src/object_rules.cpp
  PUBLIC_LIBS zeus_hal_common zeus_reference_planning zeus_reference_tracking zeus_sim_world zeus::opencv
  PRIVATE_LIBS fmt::fmt)
zeus_executable(NAME zeus-autonomy
  SOURCES src/main.cpp src/autonomy.cpp src/snapshot.cpp
  LIBS zeus_reference_mission zeus_client zeus_reference_control zeus_reference_perception
       zeus_reference_tracking zeus_reference_localisation zeus_hal_gnss zeus_hal_config
       zeus::opencv CLI11::CLI11 fmt::fmt)
