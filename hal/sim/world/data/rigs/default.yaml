# The default rig: a VLP-16 on the roof, a 1280x720 camera behind the windscreen at 15 Hz, the
# GNSS antenna on the roof. Vehicle frame: rear axle centre on the ground, x forward, y left.
lidar:
  model: vlp16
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
  distortion: [-0.05, 0.01, 0, 0, 0]
  rate_hz: 15
  # zeus-calib's convention: p_camera = T_camera_lidar * p_lidar. The camera sits 0.3 m ahead
  # of and 0.4 m below the LIDAR, looking forward (optical frame: x right, y down, z forward).
  T_camera_lidar:
    - [0, -1, 0, 0]
    - [0, 0, -1, -0.4]
    - [1, 0, 0, -0.3]
    - [0, 0, 0, 1]
gnss:
  antenna: [1.0, 0, 1.6]
