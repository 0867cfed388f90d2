# zeus-bench: the bench's process supervisor (what `./zeus bench` runs): free ports and its own
# DDS domain, the world simulator (zeus-sim), zeusd and an autonomy client as children stopped
# in order on any exit, a live status view with the judge's counts, and at the end a summary
# (the judge's verdict in it) and a plot of the driven path.
zeus_library(NAME zeus_bench_core
  SOURCES src/options.cpp src/resources.cpp src/console.cpp src/supervisor.cpp src/plan.cpp
          src/observer.cpp src/report.cpp src/scenario.cpp src/sim_control.cpp
          src/stepper.cpp
  PUBLIC_LIBS zeus_hal_common zeus_client zeus_client_route zeus_sim_world nlohmann_json::nlohmann_json
              fmt::fmt
  PRIVATE_LIBS zeus_hal_config zeus::opencv)

zeus_executable(NAME zeus-bench SOURCES src/main.cpp LIBS zeus_bench_core zeus_hal_config)
target_compile_definitions(zeus-bench PRIVATE ZEUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
