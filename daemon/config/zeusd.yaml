# zeusd configuration — every key with its default value and why.
# Run: zeusd --config zeusd.yaml   (the values below are also the built-in defaults; only
# vehicle.profile is required). Unknown keys are errors: a typo must never silently fall back
# to a default on a car. Relative paths are relative to THIS file's directory.

vehicle:
  # The vehicle profile: DBC path + limits + message mapping (see docs/vehicle.md).
  profile: ../profiles/zeus_dbw.yaml
  # Optional: use this DBC instead of the one the profile names (e.g. an opendbc checkout).
  dbc: ""

can:
  # The vehicle bus. vbus:NAME is the userspace bench bus (no root, no kernel CAN);
  # socketcan:IFACE is a real or virtual kernel interface (can0, vcan0).
  bus: vbus:bench

control:
  # Control loop rate. 100 Hz matches the fastest by-wire command cycle (10 ms).
  rate_hz: 100
  # How often the one-line status is logged and pushed to systemd (STATUS=).
  status_period_s: 1.0
  # SIGTERM while engaged: safe stop to standstill first; exit anyway after this long.
  shutdown_timeout_s: 15.0
  # This many consecutive deadline overruns (10 = 100 ms at 100 Hz) make the loop unhealthy:
  # zeusd stops petting the systemd watchdog so systemd restarts it.
  overrun_streak_unhealthy: 10
  # SCHED_FIFO priority (1-99) for the control thread and Cyclone's receive threads (which step
  # commands on arrival), so a busy computer cannot delay a step; 0 = normal scheduling. On a
  # car, set one (e.g. 50) and give zeusd CAP_SYS_NICE or an RLIMIT_RTPRIO (the shipped unit
  # forbids it: see daemon/systemd/zeusd.service); zeusd then refuses to start rather than run
  # without it. Driver threads and Cyclone's other threads stay at normal priority.
  realtime_priority: 0

health:
  # A driver thread that has not come back from its device for this long is reported dead,
  # whatever its last health said (a hung driver must not look healthy).
  driver_stall_timeout_s: 0.5

# Sensor drivers, each on its own worker thread (a slow or hung device never delays a control
# tick; publishing a 2 MB cloud happens there too). None by default. A driver whose device is
# absent at start-up does not stop zeusd: it reports dead and is retried with back-off. Health
# goes stale once the newest sample is older than 2 / expected_rate_hz and the safety core then
# applies `reaction`. Keys common to every kind (all but reaction and frame_id are required):
#   name              unique; the DDS topic and the health rule use it (rt/zeus/<kind>/<name>/...)
#   kind              gnss | lidar | camera
#   uri               the hal backend URI (see docs/gnss.md, docs/lidar.md, docs/camera.md)
#   expected_rate_hz  fixes / revolutions / frames per second the device should deliver
#   reaction: warn    ignore | warn (logged + status) | slow (speed capped at the profile's
#                     slow_speed_mps) | safe_stop (ENGAGED -> SAFE_STOP, arming refused)
#   frame_id: <name>  header.frame_id of every published sample
# gnss (NMEA 0183 and NovAtel OEM7 are both decoded from one port):
#   protocol: auto    auto | nmea | oem7: which receiver output is published (a receiver that
#                     sends both would otherwise publish each fix twice)
#   origin: none      [lat_deg, lon_deg, alt_hae_m] of the local ENU frame; with it ...
#   bias_enu_m: [0, 0, 0]  ... this GNSS-minus-map offset (metres E, N, U) is removed from
#                     every published fix (the Zeus paper measured [0.7, 0.9, 1.2])
# lidar (Velodyne, udp:HOST:PORT?position=PORT or pcap:FILE):
#   model: auto       auto (detected from the packets) | vlp16 | vlp32c | hdl32e | hdl64e_s2 |
#                     hdl64e_s3
#   calibration: ""   db.xml or ROS yaml; "" = builtin nominal angles (VLP-16, HDL-32E only)
#   return_mode: all  all | strongest | last: which returns of a dual-return sensor are kept
#   cut_azimuth_deg: 0  each revolution starts at this azimuth [0, 360)
# camera (v4l2:, gst:, file:, folder:, mjpeg:http://..., rtsp://...):
#   width: 0, height: 0  requested size, frames are resized to it (0 = the device's default)
#   rate_hz: 0        frame rate asked of the device (0 = its default)
#   pixel_format: ""  V4L2 FOURCC asked of the device, e.g. MJPG, YUYV ("" = default)
#   encoding: rgb8    rgb8 | bgr8 of the raw sensor_msgs/Image (bgr8 skips a conversion)
#   raw: true         publish rt/zeus/camera/<name>/image_raw
#   jpeg: false       also publish .../image_raw/compressed (format "jpeg"), for streaming
#   jpeg_quality:     1..100: encode every JPEG at this quality. Unset: a camera's own JPEG
#                     (MJPEG over HTTP, frame at the configured size) goes out byte for byte,
#                     other frames are encoded at 85
# Example (the bench's simulators):
#   - {name: gnss, kind: gnss, uri: "tcp:127.0.0.1:5017", expected_rate_hz: 10, reaction: slow}
#   - {name: lidar, kind: lidar, uri: "udp:127.0.0.1:2368?position=8308", expected_rate_hz: 10,
#      model: vlp16, reaction: safe_stop}
#   - {name: front, kind: camera, uri: "mjpeg:http://127.0.0.1:8090/stream.mjpg",
#      expected_rate_hz: 20, jpeg: true, reaction: warn}
drivers: []

# The sensors' mounting, published once at start-up on rt/tf_static (tf2_msgs/TFMessage, ROS 2's
# static broadcaster QoS) for every client: each entry is the pose of `child` in `parent`
# (p_parent = R * p_child + t). A sensor's frame is its driver's frame_id (default: its name).
# Either the numbers, translation_m: [x, y, z] and rotation_xyzw: [x, y, z, w] (unit within
# 1e-4, normalised), or `from:` zeus-calib's extrinsics file (relative: to this file), whose
# camera_frame and lidar_frame must be the entry's two frames: parent LIDAR, child camera takes
# T_lidar_camera; parent camera, child LIDAR takes T_camera_lidar (zeus-calib prints the entry).
# One parent per frame, no cycles. Example:
#   - {parent: base_link, child: lidar, translation_m: [1.2, 0, 1.9], rotation_xyzw: [0, 0, 0, 1]}
#   - {parent: lidar, child: front, from: calibration/extrinsics.yaml}
transforms: []

link:
  # Serve the DDS topics (vehicle state, status, sensors) and accept commands.
  enabled: true
  # Cyclone DDS domain id; clients must use the same one.
  domain_id: 0
  # Commands whose timestamp is older than this are rejected as stale.
  max_command_age_s: 0.05
  # The local stop socket: estop, disengage and reset without DDS (`zeusctl estop --local`),
  # for an operator on this machine even when the DDS domain is flooded, forged or full. Mode
  # 0660 (zeusd's user and group). "auto" = $XDG_RUNTIME_DIR/zeus/zeusd-<domain_id>.sock if
  # XDG_RUNTIME_DIR is set, else /run/zeusd/zeusd-<domain_id>.sock; "" = none (not advised).
  stop_socket: auto
  # DDS Security (docs/security.md): this zeusd's identity directory, made with
  # `zeusctl keys issue zeusd --role zeusd --ca KEYS` and copied here. Only participants holding
  # identities of the same CAs and governance see the car; only commander identities command.
  identity: /etc/zeus/identity
  # Without an identity zeusd refuses to start unless this is true: then ANY process that
  # reaches the DDS domain can arm and drive the car (the bench, on loopback, sets it).
  unsecured_anyone_may_command: false

recording:
  # Record the CAN bus from start-up to this candump -L log ("" = off).
  path: ""
  # SIGUSR1 starts/stops a recording into this directory (zeusd-<UTC time>.log);
  # "" = the working directory (under systemd: /var/lib/zeusd).
  directory: ""

log:
  # trace | debug | info | warn | error | critical | off
  level: info
  # text (human) | json (one object per line, for journald/jq)
  format: text
