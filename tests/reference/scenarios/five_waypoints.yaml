# A route through five waypoints: King Street eastbound from Queen Street, a full stop at the
# all-way stop (node 5, 12 m west of College Street), left onto College Street northbound, and
# to a stop before the tunnel.
map: ../../../hal/sim/world/data/town.osm
rig: ../../../hal/sim/world/data/rigs/default.yaml
seed: 21
start: {x: -90, y: -1.75, yaw_deg: 0, gear: drive}
route:
  - [-90, -1.75]
  - [-60, -1.75]
  - [-30, -1.75]
  - [1.75, 20]
  - [1.75, 45]
