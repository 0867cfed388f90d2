// The road map the world is built on, read from OpenStreetMap data (XML .osm, .osm.pbf, gzip or
// bzip2 compressed) with libosmium and placed in a local ENU frame around an origin. Tags read
// are documented in docs/sim.md ("The map"); other OSM tags are ignored, so a real extract
// loads, but an unknown `zeus:` tag or a bad value of a read tag is a MapError.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "zeus/hal/config_error.hpp"
#include "zeus/sim_world/geometry.hpp"

namespace zeus::sim_world {

// what(): "<file>: <node|way> <id>: tag <key>: <problem> ('<value>')".
class MapError : public hal::ConfigError {
 public:
  using hal::ConfigError::ConfigError;
};

struct Lane {
  std::int64_t road_id = 0;
  int index = 0;        // 0 = the rightmost lane of its direction
  bool forward = true;  // runs along the way's node order
  double width_m = 3.5;
  std::vector<Vec2> centre;  // in driving order
};

struct Road {
  std::int64_t id = 0;
  std::string name;
  std::string highway;  // the OSM class (residential, primary, ...)
  std::vector<Vec2> centre;
  int lanes = 2;
  double width_m = 7.0;
  bool oneway = false;
  bool tunnel = false;
  double speed_limit_mps = 0;  // 0 = not posted
  std::vector<Lane> lane_centrelines;
};

// Where a road's traffic must stop, across the lanes it applies to.
enum class StopControl : std::uint8_t { kStopSign, kTrafficLight };
struct StopLine {
  std::int64_t node_id = 0;
  std::int64_t road_id = 0;
  StopControl control = StopControl::kStopSign;
  bool forward = true;  // applies to traffic running along the way's node order
  Vec2 a, b;            // the line's ends (a on the road's centre, b on its edge)
  Vec2 travel;          // unit direction of the traffic it stops
};

struct StopSign {
  std::int64_t node_id = 0;
  Vec2 position;          // the post, at the road edge
  double facing_yaw = 0;  // the sign face points this way (towards approaching traffic)
};

enum class LightMode : std::uint8_t { kTimed, kFlashingYellow, kFlashingRed, kOff };
struct TrafficLightSpec {
  std::int64_t node_id = 0;
  Vec2 position;  // the pole, at the road edge
  double facing_yaw = 0;
  LightMode mode = LightMode::kTimed;
  double green_s = 20, yellow_s = 3, red_s = 20, offset_s = 0;
};

struct Crosswalk {
  std::int64_t node_id = 0;
  std::int64_t road_id = 0;
  Vec2 centre;
  Vec2 along;           // unit direction of the road at the crossing
  double length_m = 7;  // across the road
  double width_m = 3;   // along the road
};

struct ParkingLot {
  std::int64_t way_id = 0;
  std::vector<Vec2> outline;  // closed: last point equals the first
};

struct MapOrigin {
  double lat_deg = 0, lon_deg = 0, alt_hae_m = 0;
};

struct Map {
  std::string source;
  MapOrigin origin;
  std::vector<Road> roads;
  std::vector<StopLine> stop_lines;
  std::vector<StopSign> stop_signs;
  std::vector<TrafficLightSpec> lights;
  std::vector<Crosswalk> crosswalks;
  std::vector<ParkingLot> parking_lots;

  const Road* road(std::int64_t id) const;
  // The road whose paved area contains p (nearest centre first), or nullptr.
  const Road* road_at(Vec2 p) const;
  // Posted limit where p is; 0 when off road or not posted.
  double speed_limit_at(Vec2 p) const;
  // True inside a road tagged tunnel=yes (GNSS has no sky there).
  bool in_tunnel(Vec2 p) const;
};

// Reads a map; the format comes from the file name (.osm, .osm.pbf, .osm.gz, .osm.bz2).
Map load_map(const std::filesystem::path& path);
// The same from OSM XML text (tests, embedded maps); `source_name` prefixes errors.
Map parse_map_xml(const std::string& xml, const std::string& source_name);

// Distance from p to a polyline and the unit tangent of its nearest segment.
struct PolylineProjection {
  double distance_m = 0;
  double along_m = 0;  // arc length of the nearest point
  Vec2 tangent;
};
PolylineProjection project_onto(const std::vector<Vec2>& polyline, Vec2 p);
// The polyline shifted sideways by `offset_m` (positive = left of its direction).
std::vector<Vec2> offset_polyline(const std::vector<Vec2>& polyline, double offset_m);

}  // namespace zeus::sim_world
