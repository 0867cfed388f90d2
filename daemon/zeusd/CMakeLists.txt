# zeusd: wires the CAN HAL, the vehicle profile, the pure safety core, the drivers and the DDS
# link into one 100 Hz process.
#  zeus_daemon_core  process plumbing (config with its transforms, epoll/timerfd/signalfd loop, step
#                    scheduler, deadline monitor, command stamps, real-time scheduling, systemd
#                    notify, driver workers, shutdown sequencing), unit-tested directly
#  zeus_daemon       the daemon itself (needs zeus_vehicle_adapter, zeus_hal_can, zeus_link):
#                    the wiring (daemon.cpp), the control loop and its parts (bus port, link
#                    intake, request inbox, step reporter), and the sensor adapters
#                    (zeus_hal_gnss, zeus_hal_lidar, zeus_hal_camera)
#  zeusd             the executable
zeus_library(NAME zeus_daemon_core
  SOURCES
    src/command_stamp.cpp
    src/config.cpp
    src/deadline_monitor.cpp
    src/driver_worker.cpp
    src/event_loop.cpp
    src/logging.cpp
    src/memory_lock.cpp
    src/process_threads.cpp
    src/realtime.cpp
    src/shutdown_sequencer.cpp
    src/step_log.cpp
    src/step_scheduler.cpp
    src/systemd_notifier.cpp
    src/transforms_config.cpp
  PUBLIC_LIBS zeus_hal_common zeus_hal_config zeus_safety zeus_interface Threads::Threads fmt::fmt
  PRIVATE_LIBS spdlog::spdlog nlohmann_json::nlohmann_json PkgConfig::SYSTEMD)

zeus_library(NAME zeus_daemon
  SOURCES
    src/bus_intake.cpp
    src/bus_port.cpp
    src/bus_recorder.cpp
    src/file_writer_thread.cpp
    src/control_loop.cpp
    src/daemon.cpp
    src/link_intake.cpp
    src/local_stop_server.cpp
    src/request_inbox.cpp
    src/sensor_hub.cpp
    src/status_report.cpp
    src/step_reporter.cpp
    src/drivers/camera_adapter.cpp
    src/drivers/gnss_adapter.cpp
    src/drivers/lidar_adapter.cpp
    src/drivers/sensor_messages.cpp
  PUBLIC_LIBS zeus_daemon_core zeus_dbc zeus_hal_can zeus_safety zeus_vehicle_adapter zeus_link
              zeus_hal_gnss zeus_hal_lidar zeus_hal_camera zeus_interface_record
  PRIVATE_LIBS fmt::fmt spdlog::spdlog)
zeus_executable(NAME zeusd
  SOURCES src/main.cpp
  LIBS zeus_daemon CLI11::CLI11 spdlog::spdlog)
