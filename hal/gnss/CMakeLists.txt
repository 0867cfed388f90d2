# GNSS: one framer for NMEA 0183 and NovAtel OEM7 (ASCII + binary), typed decoders and
# encoders side by side, fix assembly, local ENU, and the GnssDriver the daemon runs.
zeus_library(NAME zeus_hal_gnss
  SOURCES src/types.cpp src/framer.cpp src/nmea_fields.cpp src/nmea_decode.cpp
          src/nmea_encode.cpp src/nmea_assembler.cpp src/oem7_tables.cpp
          src/oem7_codec.cpp src/oem7_converter.cpp src/decoder.cpp
          src/local_frame.cpp src/health_tracker.cpp src/gnss_driver.cpp
  PUBLIC_LIBS zeus_hal_io zeus_hal_common
  PRIVATE_LIBS zeus::geographiclib Threads::Threads)

zeus_executable(NAME zeus-gnss
  SOURCES tools/zeus_gnss_main.cpp tools/tpv.cpp
  LIBS zeus_hal_gnss zeus_hal_cli nlohmann_json::nlohmann_json)
