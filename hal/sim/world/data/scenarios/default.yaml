# The bench's default drive: King Street eastbound through a signal (node 2), the all-way stop
# at College Street (node 5) and the crosswalk (node 8), where a pedestrian crosses as the car
# comes and another waits at the curb. About 250 m; map coordinates are metres east/north of
# the map origin (the College/King intersection).
map: ../town.osm
rig: ../rigs/default.yaml
seed: 1
start: {x: -150, y: -1.75, yaw_deg: 0, speed_mps: 0, gear: drive}
route:
  - [-150, -1.75]
  - [100, -1.75]
actors:
  - {kind: pedestrian, name: crossing, path: [[59, -6], [59, 6]], speed_mps: 1.4, trigger_distance_m: 30}
  - {kind: pedestrian, name: curb, path: [[62, -5.5]]}
  - {kind: parked_car, name: parked, position: [45, -30], yaw_deg: 90}
