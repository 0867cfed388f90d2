# A static obstacle in the lane: a 1 m box on King Street eastbound, 30 m past College Street.
# The route passes it in the oncoming lane (which is empty) and comes back: the judge counts
# the two lane-boundary crossings of the lane change and any collision.
map: ../town.osm
rig: ../rigs/default.yaml
seed: 3
start: {x: 8, y: -1.75, yaw_deg: 0, gear: drive}
route:
  - [8, -1.75]
  - [18, -1.75]
  - [26, 1.75]
  - [36, 1.75]
  - [44, -1.75]
  - [100, -1.75]
actors:
  - {kind: box, name: obstacle, position: [31, -1.75], yaw_deg: 0, size: [1, 1, 1]}
