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

health:
  # A driver thread that has not come back from its device for this long is reported dead,
  # whatever its last health said (a hung driver must not look healthy).
  driver_stall_timeout_s: 0.5

# Sensor drivers, each on its own thread. reaction: what the safety core does when the driver
# is stale or dead: ignore | warn | slow (cap speed) | safe_stop. None by default.
# Example:
#   - name: gnss
#     kind: gnss            # gnss | lidar | camera
#     uri: tcp:127.0.0.1:3001
#     expected_rate_hz: 10
#     reaction: slow
drivers: []

link:
  # Serve the DDS topics (vehicle state, status, sensors) and accept commands.
  enabled: true
  # Cyclone DDS domain id; clients must use the same one.
  domain_id: 0
  # Commands whose timestamp is older than this are rejected as stale.
  max_command_age_s: 0.05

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
