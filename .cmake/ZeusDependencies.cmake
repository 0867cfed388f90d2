# Every third-party package zeus uses, all from Debian 12 (see .ci/debian-packages.txt).
# Found once here so each subdirectory just links the imported targets.

find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)

# SocketCAN: kernel UAPI headers (linux-libc-dev), no library.
include(CheckIncludeFileCXX)
check_include_file_cxx(linux/can/raw.h ZEUS_HAVE_SOCKETCAN_HEADERS)
if(NOT ZEUS_HAVE_SOCKETCAN_HEADERS)
  message(FATAL_ERROR "linux/can/raw.h not found: install linux-libc-dev")
endif()

# Only the modules zeus includes: the camera driver, its simulator and the calibration.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
# Eigen: the calibration's geometry (plane fits, SVD initialisation, transforms).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# PCL's config is chatty and slow; ask only for what we use: point types (the LIDAR's PCL
# conversion), PCD reading, k-d search and plane/cluster segmentation (the calibration's board
# search; the reference autonomy's plain-PCL baseline: crop box, RANSAC plane, clusters).
find_package(PCL 1.13 REQUIRED COMPONENTS common io kdtree search segmentation filters sample_consensus)
find_package(CycloneDDS REQUIRED)
# DDS Security: Debian's libddsc0debian ships the three plugins in a private directory that
# Cyclone's loader does not search, so zeus hands Cyclone their full paths. libcrypto makes the
# certificates and signs the governance and permissions documents (zeusctl keys).
find_path(ZEUS_DDS_SECURITY_PLUGIN_DIR libdds_security_auth.so
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian REQUIRED NO_DEFAULT_PATH)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
find_package(Ceres REQUIRED)

find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Debian ships only a Find module (under /usr/share/cmake/geographiclib); wrap it in a target.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
add_library(zeus_geographiclib INTERFACE)
target_include_directories(zeus_geographiclib SYSTEM INTERFACE ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(zeus_geographiclib INTERFACE ${GeographicLib_LIBRARIES})
add_library(zeus::geographiclib ALIAS zeus_geographiclib)
if(ZEUS_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
pkg_check_modules(PCAP REQUIRED IMPORTED_TARGET libpcap)
# Ipopt (coinor-libipopt-dev): the reference NLP solver the autonomy's MPC is checked against.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
# zstd and lz4: the MCAP writer's chunk compression (the two the MCAP specification names).
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
# expat: the LIDAR driver reads Velodyne db.xml calibrations with it.
find_package(EXPAT REQUIRED)
# libosmium (header only): the world simulator reads OSM maps (XML, PBF, gzip/bzip2 compressed)
# through osmium/io/any_input.hpp, which needs expat, zlib and bzip2 (protozero comes with it).
find_path(OSMIUM_INCLUDE_DIR osmium/io/any_input.hpp REQUIRED)
find_package(ZLIB REQUIRED)
find_package(BZip2 REQUIRED)
add_library(zeus_osmium INTERFACE)
target_include_directories(zeus_osmium SYSTEM INTERFACE ${OSMIUM_INCLUDE_DIR})
target_link_libraries(zeus_osmium INTERFACE EXPAT::EXPAT ZLIB::ZLIB BZip2::BZip2 Threads::Threads)
add_library(zeus::osmium ALIAS zeus_osmium)

# PCL exports plain variables; wrap them so targets can link one name.
add_library(zeus_pcl INTERFACE)
target_include_directories(zeus_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
target_link_libraries(zeus_pcl INTERFACE ${PCL_LIBRARIES})
target_compile_definitions(zeus_pcl INTERFACE ${PCL_DEFINITIONS})
add_library(zeus::pcl ALIAS zeus_pcl)

add_library(zeus_opencv INTERFACE)
target_include_directories(zeus_opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(zeus_opencv INTERFACE ${OpenCV_LIBS})
add_library(zeus::opencv ALIAS zeus_opencv)

find_program(ZEUS_IDLC idlc REQUIRED)
