# An HDL-64E S2 (the sztaki calibration from the shared corpus, beside the clone) and the same
# camera as the default rig: the real-time-factor configuration.
lidar:
  model: hdl64e_s2
  calibration: ../../../../../../shared/data/velodyne/calibration/64e_s2.1-sztaki.xml
  rpm: 600
  T_vehicle_lidar: {position: [1.2, 0, 1.9], rpy_rad: [0, 0, 0]}
camera:
  width: 1280
  height: 720
  fx: 900
  fy: 900
  cx: 640
  cy: 360
  model: plumb_bob
  rate_hz: 15
  T_camera_lidar:
    - [0, -1, 0, 0]
    - [0, 0, -1, -0.4]
    - [1, 0, 0, -0.3]
    - [0, 0, 0, 1]
