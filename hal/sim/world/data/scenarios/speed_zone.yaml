# The speed zone: King Street east of x = 120 m is posted 19.7 mph (8.8 m/s), east of
# Spadina Avenue (x = 210 m) 14.8 mph (6.6 m/s); the map's maxspeed tags carry the limits.
# Spadina's signals flash red (stop, then go) and King's flash yellow.
map: ../town.osm
rig: ../rigs/default.yaml
seed: 6
start: {x: 100, y: -1.75, yaw_deg: 0, gear: drive}
route:
  - [100, -1.75]
  - [290, -1.75]
