# The traffic-light intersection: King Street eastbound to the signal at Queen Street (node 2).
# The light is green for 10 s, yellow for 3, then red for 15: a car keeping to the limit
# arrives on yellow or red and must stop at the line until green.
map: ../town.osm
rig: ../rigs/default.yaml
seed: 4
start: {x: -190, y: -1.75, yaw_deg: 0, gear: drive}
route:
  - [-190, -1.75]
  - [-60, -1.75]
lights:
  - {node: 2, green_s: 10, yellow_s: 3, red_s: 15, offset_s: 0, mode: timed}
  - {node: 15, green_s: 10, yellow_s: 3, red_s: 15, offset_s: 14, mode: timed}
  - {node: 16, green_s: 10, yellow_s: 3, red_s: 15, offset_s: 14, mode: timed}
