# The bench's default route on the shipped town (hal/sim/world/data/town.osm): north on
# Spadina Avenue's northbound lane, right onto King Street's eastbound lane, through the
# all-way stop, and to a stop 40 m east of the map's origin (about 190 m). Coordinates are
# WGS84; x/y in the comments are metres east/north of the map's origin (node 6).
map: ../../../hal/sim/world/data/town.osm
origin: {lat: 43.6629, lon: -79.3957, alt: 76}
speed_mps: 6
route:
  - {lat: 43.66235997, lon: -79.39691809}  # x  -98.25, y -60.00
  - {lat: 43.66253998, lon: -79.39691809}  # x  -98.25, y -40.00
  - {lat: 43.66271999, lon: -79.39691809}  # x  -98.25, y -20.00
  - {lat: 43.66279199, lon: -79.39691809}  # x  -98.25, y -12.00
  - {lat: 43.66281587, lon: -79.39691376}  # x  -97.90, y  -9.35
  - {lat: 43.66283812, lon: -79.39690107}  # x  -96.88, y  -6.88
  - {lat: 43.66285723, lon: -79.39688087}  # x  -95.25, y  -4.75
  - {lat: 43.66287189, lon: -79.39685455}  # x  -93.12, y  -3.12
  - {lat: 43.66288111, lon: -79.39682390}  # x  -90.65, y  -2.10
  - {lat: 43.66288425, lon: -79.39679101}  # x  -88.00, y  -1.75
  - {lat: 43.66288425, lon: -79.39656785}  # x  -70.00, y  -1.75
  - {lat: 43.66288425, lon: -79.39619592}  # x  -40.00, y  -1.75
  - {lat: 43.66288425, lon: -79.39582398}  # x  -10.00, y  -1.75
  - {lat: 43.66288425, lon: -79.39545204}  # x   20.00, y  -1.75
  - {lat: 43.66288425, lon: -79.39520408}  # x   40.00, y  -1.75
