# The pedestrian crosswalk (node 8, 60 m east of College Street) with both pedestrians of the
# challenge: one walks across at 1.4 m/s when the car is 25 m away, one stands at the curb and
# never crosses (the car must not wait for ever).
map: ../town.osm
rig: ../rigs/default.yaml
seed: 5
start: {x: 20, y: -1.75, yaw_deg: 0, gear: drive}
route:
  - [20, -1.75]
  - [110, -1.75]
actors:
  - {kind: pedestrian, name: crossing, path: [[59, -6], [59, 6]], speed_mps: 1.4, trigger_distance_m: 25}
  - {kind: pedestrian, name: curb, path: [[61.5, 5.5]]}
