# Velodyne LIDAR driver: packet codec, calibration, decoder, revolution assembly, UDP and pcap
# sources, the threaded driver with health; PCL conversion in its own small target.
zeus_library(NAME zeus_hal_lidar
  SOURCES
    src/model.cpp
    src/calibration.cpp
    src/calibration_yaml.cpp
    src/calibration_xml.cpp
    src/packet.cpp
    src/decoder.cpp
    src/model_detector.cpp
    src/time_join.cpp
    src/scanner.cpp
    src/packet_source.cpp
    src/udp_source.cpp
    src/pcap_source.cpp
    src/lidar_driver.cpp
  PUBLIC_LIBS zeus_hal_common zeus_hal_uri Threads::Threads
  PRIVATE_LIBS zeus_hal_io zeus_hal_config yaml-cpp EXPAT::EXPAT PkgConfig::PCAP)

# pcl::PointCloud conversion for PCL-based autonomy stacks; only they pay for PCL headers.
zeus_library(NAME zeus_hal_lidar_pcl
  SOURCES src/pcl_conversion.cpp
  PUBLIC_LIBS zeus_hal_lidar zeus::pcl)

zeus_executable(NAME zeus-lidar
  SOURCES tools/zeus_lidar_main.cpp tools/capture_reader.cpp tools/cloud_writers.cpp
  LIBS zeus_hal_lidar_pcl zeus_hal_cli nlohmann_json::nlohmann_json)
