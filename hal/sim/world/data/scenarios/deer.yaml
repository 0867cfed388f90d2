# The deer: on College Street northbound a deer stands at the west edge and bolts across the
# road when the car comes within 10 m of it.
map: ../town.osm
rig: ../rigs/default.yaml
seed: 7
start: {x: 1.75, y: -140, yaw_deg: 90, gear: drive}
route:
  - [1.75, -140]
  - [1.75, -25]
actors:
  - {kind: deer, name: deer, path: [[-5, -75], [9, -75]], speed_mps: 6, trigger_distance_m: 10}
