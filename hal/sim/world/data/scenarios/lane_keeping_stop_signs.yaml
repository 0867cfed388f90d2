# Lane keeping with a stop sign: College Street northbound from the south, a full stop at the
# all-way stop (node 19, 12 m south of King Street), across the intersection and on through
# the tunnel (no GNSS fix in it).
map: ../town.osm
rig: ../rigs/default.yaml
seed: 2
start: {x: 1.75, y: -140, yaw_deg: 90, gear: drive}
route:
  - [1.75, -140]
  - [1.75, 140]
