# Camera driver: OpenCV capture (V4L2, GStreamer, file, image folder, network stream), frame
# stamping, optional JPEG, the threaded driver with health.
zeus_library(NAME zeus_hal_camera
  SOURCES src/capture.cpp src/mjpeg_http.cpp src/camera_driver.cpp
  PUBLIC_LIBS zeus_hal_common zeus_hal_uri zeus::opencv Threads::Threads
  PRIVATE_LIBS fmt::fmt)
