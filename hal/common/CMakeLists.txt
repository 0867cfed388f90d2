# Pieces shared by every hal driver: health reporting, the bounded hand-off queue, the
# reading thread that can be abandoned when a device read hangs, the reading loop of the
# threaded drivers, the retry back-off, the clocks and the configuration error (header-only,
# so the safety core can use the health vocabulary without linking anything). Each library
# here has its own include root, so a target sees the headers of what it links and no more.
add_library(zeus_hal_common INTERFACE)
zeus_public_headers(zeus_hal_common ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(zeus_hal_common INTERFACE cxx_std_20)

# The URI grammar every backend is picked by (CAN bus, byte-stream transport, LIDAR, camera):
# uri/include/zeus/hal/uri.hpp.
zeus_library(NAME zeus_hal_uri SOURCES src/uri.cpp INCLUDE uri/include
  PUBLIC_LIBS zeus_hal_common)

# The strict YAML reader every configuration loader uses (config/include/zeus/hal/
# yaml_reader.hpp); its errors are hal::ConfigError (zeus/hal/config_error.hpp, header-only in
# zeus_hal_common for code that reads no YAML).
zeus_library(NAME zeus_hal_config SOURCES src/yaml_reader.cpp INCLUDE config/include
  PUBLIC_LIBS zeus_hal_common yaml-cpp
  PRIVATE_LIBS fmt::fmt)

# The shape every command-line tool shares (cli/include/zeus/hal/cli_tool.hpp): help with
# examples, --version, exit statuses 0/1/2, stop on Ctrl-C.
zeus_library(NAME zeus_hal_cli SOURCES src/cli_tool.cpp INCLUDE cli/include
  PUBLIC_LIBS zeus_hal_common CLI11::CLI11)

# MCAP recording files (Foxglove, ROS 2 bags): the format writer alone; CRCs from zlib.
zeus_library(NAME zeus_hal_mcap SOURCES src/mcap_writer.cpp
  PRIVATE_LIBS ZLIB::ZLIB PkgConfig::ZSTD PkgConfig::LZ4)
