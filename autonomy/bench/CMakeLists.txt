# zeus-bench: the bench's process supervisor (what `./zeus bench` runs): free ports and its own
# DDS domain, the simulators, zeusd and an autonomy client as children stopped in order on any
# exit, a live status view, and at the end a summary and a plot of the driven path.
zeus_library(NAME zeus_bench_core
  SOURCES src/options.cpp src/resources.cpp src/console.cpp src/supervisor.cpp src/plan.cpp
          src/observer.cpp src/report.cpp src/scenario.cpp
  PUBLIC_LIBS zeus_client zeus_client_route fmt::fmt
  PRIVATE_LIBS zeus_sim_world zeus_hal_config nlohmann_json::nlohmann_json zeus::opencv)

zeus_executable(NAME zeus-bench SOURCES src/main.cpp LIBS zeus_bench_core zeus_hal_config)
target_compile_definitions(zeus-bench PRIVATE ZEUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
