// OSM -> Map: libosmium reads the file into plain nodes and ways, then each element's tags are
// interpreted with errors naming the element and the tag.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <numbers>
#include <osmium/handler.hpp>
#include <osmium/io/any_input.hpp>
#include <osmium/visitor.hpp>
#include <set>
#include <string_view>

#include "zeus/gnss/local_frame.hpp"
#include "zeus/sim_world/map.hpp"

namespace zeus::sim_world {
namespace {

using Tags = std::map<std::string, std::string>;

struct RawNode {
  std::int64_t id = 0;
  double lat = 0, lon = 0;
  Tags tags;
};
struct RawWay {
  std::int64_t id = 0;
  std::vector<std::int64_t> refs;
  Tags tags;
};

struct Collector : osmium::handler::Handler {
  std::map<std::int64_t, RawNode> nodes;
  std::vector<RawWay> ways;
  static Tags tags_of(const osmium::TagList& list) {
    Tags tags;
    for (const osmium::Tag& tag : list) tags[tag.key()] = tag.value();
    return tags;
  }
  void node(const osmium::Node& n) {
    RawNode raw{n.id(), 0, 0, tags_of(n.tags())};
    if (n.location().valid()) {
      raw.lat = n.location().lat();
      raw.lon = n.location().lon();
    } else {
      raw.lat = raw.lon = std::nan("");
    }
    nodes[n.id()] = std::move(raw);
  }
  void way(const osmium::Way& w) {
    RawWay raw{w.id(), {}, tags_of(w.tags())};
    for (const osmium::NodeRef& ref : w.nodes()) raw.refs.push_back(ref.ref());
    ways.push_back(std::move(raw));
  }
};

const std::set<std::string, std::less<>> kRoadClasses = {
    "motorway",     "trunk",        "primary",        "secondary",     "tertiary",
    "unclassified", "residential",  "service",        "living_street", "motorway_link",
    "trunk_link",   "primary_link", "secondary_link", "tertiary_link"};

// The zeus: tags each kind of element may carry.
const std::set<std::string, std::less<>> kZeusNodeTags = {
    "zeus:origin", "zeus:green", "zeus:yellow",         "zeus:red",
    "zeus:offset", "zeus:mode",  "zeus:crossing_width", "zeus:alt"};
const std::set<std::string, std::less<>> kZeusWayTags = {};

class Interpreter {
 public:
  Interpreter(std::string source, Collector& data) : source_(std::move(source)), data_(data) {}

  Map run(const osmium::io::Header& header);

 private:
  [[noreturn]] void fail(std::string_view kind, std::int64_t id, std::string_view key,
                         std::string_view problem, std::string_view value) const {
    throw MapError(source_ + ": " + std::string(kind) + " " + std::to_string(id) + ": tag " +
                   std::string(key) + ": " + std::string(problem) + " ('" + std::string(value) +
                   "')");
  }
  double number(std::string_view kind, std::int64_t id, const Tags& tags, const std::string& key,
                double fallback, double min, double max) const;
  double speed(std::int64_t way, const std::string& value) const;
  bool yes_no(std::string_view kind, std::int64_t id, const Tags& tags, const std::string& key,
              bool fallback) const;
  void check_zeus_tags(std::string_view kind, std::int64_t id, const Tags& tags,
                       const std::set<std::string, std::less<>>& allowed) const;
  Vec2 place(const RawNode& n) const {
    const gnss::Enu e = frame_->to_enu(n.lat, n.lon, map_.origin.alt_hae_m);
    return {e.east_m, e.north_m};
  }
  void add_road(const RawWay& way);
  void add_parking(const RawWay& way);
  void add_road_node(const RawNode& node, const Road& road, std::size_t index);

  std::string source_;
  Collector& data_;
  Map map_;
  std::unique_ptr<gnss::LocalFrame> frame_;
  std::map<std::int64_t, std::pair<std::int64_t, std::size_t>> road_of_node_;
};

double Interpreter::number(std::string_view kind, std::int64_t id, const Tags& tags,
                           const std::string& key, double fallback, double min, double max) const {
  const auto it = tags.find(key);
  if (it == tags.end()) return fallback;
  std::string_view text = it->second;
  if (text.ends_with(" m")) text.remove_suffix(2);
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size() || !std::isfinite(value))
    fail(kind, id, key, "not a number", it->second);
  if (value < min || value > max)
    fail(kind, id, key, "outside [" + std::to_string(min) + ", " + std::to_string(max) + "]",
         it->second);
  return value;
}

double Interpreter::speed(std::int64_t way, const std::string& value) const {
  // OSM maxspeed: "50" (km/h), "50 km/h", "30 mph", "none". Decimals are accepted for the
  // posted limits of test courses (19.7 mph).
  if (value == "none") return 0;
  std::string_view text = value;
  double to_mps = 1000.0 / 3600.0;
  for (const auto& [suffix, factor] : {std::pair{std::string_view{" mph"}, 1609.344 / 3600.0},
                                       std::pair{std::string_view{" km/h"}, 1000.0 / 3600.0},
                                       std::pair{std::string_view{" kmh"}, 1000.0 / 3600.0}})
    if (text.ends_with(suffix)) {
      text.remove_suffix(suffix.size());
      to_mps = factor;
    }
  double number_value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), number_value);
  if (ec != std::errc{} || end != text.data() + text.size() || !(number_value > 0) ||
      number_value > 400)
    fail("way", way, "maxspeed", "not a speed (50, 50 km/h, 30 mph or none)", value);
  return number_value * to_mps;
}

bool Interpreter::yes_no(std::string_view kind, std::int64_t id, const Tags& tags,
                         const std::string& key, bool fallback) const {
  const auto it = tags.find(key);
  if (it == tags.end()) return fallback;
  if (it->second == "yes" || it->second == "true" || it->second == "1") return true;
  if (it->second == "no" || it->second == "false" || it->second == "0") return false;
  fail(kind, id, key, "not yes or no", it->second);
}

void Interpreter::check_zeus_tags(std::string_view kind, std::int64_t id, const Tags& tags,
                                  const std::set<std::string, std::less<>>& allowed) const {
  for (const auto& [key, value] : tags)
    if (key.starts_with("zeus:") && !allowed.contains(key))
      fail(kind, id, key, "unknown zeus tag here", value);
}

void Interpreter::add_road(const RawWay& way) {
  Road road;
  road.id = way.id;
  road.highway = way.tags.at("highway");
  if (const auto it = way.tags.find("name"); it != way.tags.end()) road.name = it->second;
  road.oneway = yes_no("way", way.id, way.tags, "oneway", false);
  road.tunnel = yes_no("way", way.id, way.tags, "tunnel", false);
  road.lanes =
      static_cast<int>(number("way", way.id, way.tags, "lanes", road.oneway ? 1 : 2, 1, 8));
  if (!road.oneway && road.lanes % 2 != 0)
    fail("way", way.id, "lanes", "a two-way road needs an even lane count (or lanes:forward)",
         way.tags.at("lanes"));
  road.width_m = number("way", way.id, way.tags, "width", 3.5 * road.lanes, 2.0, 60.0);
  if (const auto it = way.tags.find("maxspeed"); it != way.tags.end())
    road.speed_limit_mps = speed(way.id, it->second);
  if (way.refs.size() < 2)
    throw MapError(source_ + ": way " + std::to_string(way.id) + ": a road needs two nodes");
  for (std::size_t i = 0; i < way.refs.size(); ++i) {
    road.centre.push_back(place(data_.nodes.at(way.refs[i])));
    road_of_node_.try_emplace(way.refs[i], way.id, i);
  }
  // Lanes: right-hand traffic, forward lanes right of the way's direction, rightmost first.
  const double lane_width = road.width_m / road.lanes;
  const int forward = road.oneway ? road.lanes : road.lanes / 2;
  for (int k = 0; k < road.lanes; ++k) {
    Lane lane;
    lane.road_id = road.id;
    lane.width_m = lane_width;
    lane.forward = k < forward;
    lane.index = lane.forward ? k : k - forward;
    // Offsets are to the left of the way's direction; rightmost lanes are furthest out.
    double offset = 0;
    if (road.oneway)
      offset = -(road.width_m / 2 - lane_width * (k + 0.5));
    else if (lane.forward)
      offset = -lane_width * (forward - k - 0.5);
    else
      offset = lane_width * (road.lanes - k - 0.5);
    lane.centre = offset_polyline(road.centre, offset);
    if (!lane.forward) std::reverse(lane.centre.begin(), lane.centre.end());
    road.lane_centrelines.push_back(std::move(lane));
  }
  map_.roads.push_back(std::move(road));
}

void Interpreter::add_parking(const RawWay& way) {
  if (way.refs.size() < 4 || way.refs.front() != way.refs.back())
    throw MapError(source_ + ": way " + std::to_string(way.id) +
                   ": amenity=parking must be a closed way (first node = last node)");
  ParkingLot lot{way.id, {}};
  for (std::int64_t ref : way.refs) lot.outline.push_back(place(data_.nodes.at(ref)));
  map_.parking_lots.push_back(std::move(lot));
}

void Interpreter::add_road_node(const RawNode& node, const Road& road, std::size_t index) {
  const std::string& kind = node.tags.at("highway");
  const Vec2 at = road.centre[index];
  const std::size_t a = index + 1 < road.centre.size() ? index : index - 1;
  const Vec2 d = road.centre[a + 1] - road.centre[a];
  const Vec2 along = d * (1.0 / norm(d));
  const Vec2 right{along.y, -along.x};
  if (kind == "crossing") {
    const double width = number("node", node.id, node.tags, "zeus:crossing_width", 3.0, 1.0, 10.0);
    map_.crosswalks.push_back({node.id, road.id, at, along, road.width_m, width});
    return;
  }
  const StopControl control = kind == "stop" ? StopControl::kStopSign : StopControl::kTrafficLight;
  std::vector<bool> directions;
  const auto dir = node.tags.find("direction");
  if (dir == node.tags.end() || dir->second == "both")
    directions = road.oneway ? std::vector<bool>{true} : std::vector<bool>{true, false};
  else if (dir->second == "forward")
    directions = {true};
  else if (dir->second == "backward")
    directions = {false};
  else
    fail("node", node.id, "direction", "not forward, backward or both", dir->second);
  for (const bool forward : directions) {
    const Vec2 travel = forward ? along : along * -1.0;
    const Vec2 side = forward ? right : right * -1.0;  // the driver's right
    // A two-way road's line spans its direction's half; a one-way road's spans it all.
    const Vec2 inner_end = road.oneway ? at - side * (road.width_m / 2) : at;
    map_.stop_lines.push_back(
        {node.id, road.id, control, forward, inner_end, at + side * (road.width_m / 2), travel});
    const Vec2 post = at + side * (road.width_m / 2 + 1.0);
    const double facing = std::atan2(-travel.y, -travel.x);
    if (control == StopControl::kStopSign) {
      map_.stop_signs.push_back({node.id, post, facing});
      continue;
    }
    TrafficLightSpec light;
    light.node_id = node.id;
    light.position = post;
    light.facing_yaw = facing;
    light.green_s = number("node", node.id, node.tags, "zeus:green", 20, 0.5, 600);
    light.yellow_s = number("node", node.id, node.tags, "zeus:yellow", 3, 0.5, 60);
    light.red_s = number("node", node.id, node.tags, "zeus:red", 20, 0.5, 600);
    light.offset_s = number("node", node.id, node.tags, "zeus:offset", 0, -3600, 3600);
    if (const auto mode = node.tags.find("zeus:mode"); mode != node.tags.end()) {
      if (mode->second == "timed")
        light.mode = LightMode::kTimed;
      else if (mode->second == "flashing_yellow")
        light.mode = LightMode::kFlashingYellow;
      else if (mode->second == "flashing_red")
        light.mode = LightMode::kFlashingRed;
      else if (mode->second == "off")
        light.mode = LightMode::kOff;
      else
        fail("node", node.id, "zeus:mode", "not timed, flashing_yellow, flashing_red or off",
             mode->second);
    }
    map_.lights.push_back(light);
  }
}

Map Interpreter::run(const osmium::io::Header& header) {
  map_.source = source_;
  // Origin: the node tagged zeus:origin=yes, else the centre of the file's bounds.
  const RawNode* origin = nullptr;
  for (const auto& [id, node] : data_.nodes) {
    check_zeus_tags("node", id, node.tags, kZeusNodeTags);
    if (!std::isfinite(node.lat))
      throw MapError(source_ + ": node " + std::to_string(id) + ": no valid lat/lon");
    if (yes_no("node", id, node.tags, "zeus:origin", false)) {
      if (origin)
        fail("node", id, "zeus:origin",
             "a second origin (node " + std::to_string(origin->id) + " is one)", "yes");
      origin = &node;
    }
  }
  if (origin) {
    map_.origin = {origin->lat, origin->lon,
                   number("node", origin->id, origin->tags, "zeus:alt", 0, -500, 9000)};
  } else if (header.box().valid()) {
    const osmium::Box box = header.box();
    map_.origin = {(box.bottom_left().lat() + box.top_right().lat()) / 2,
                   (box.bottom_left().lon() + box.top_right().lon()) / 2, 0};
  } else {
    throw MapError(source_ + ": no origin: tag one node zeus:origin=yes or give <bounds>");
  }
  frame_ = std::make_unique<gnss::LocalFrame>(
      gnss::LocalFrameConfig{map_.origin.lat_deg, map_.origin.lon_deg, map_.origin.alt_hae_m, {}});

  for (const RawWay& way : data_.ways) {
    check_zeus_tags("way", way.id, way.tags, kZeusWayTags);
    for (std::int64_t ref : way.refs)
      if (!data_.nodes.contains(ref))
        throw MapError(source_ + ": way " + std::to_string(way.id) + ": node " +
                       std::to_string(ref) + " is not in the file (cut off by the extract?)");
    const auto highway = way.tags.find("highway");
    if (highway != way.tags.end() && kRoadClasses.contains(highway->second))
      add_road(way);
    else if (const auto amenity = way.tags.find("amenity");
             amenity != way.tags.end() && amenity->second == "parking")
      add_parking(way);
  }
  for (const auto& [id, node] : data_.nodes) {
    const auto highway = node.tags.find("highway");
    if (highway == node.tags.end()) continue;
    const std::string& kind = highway->second;
    if (kind != "stop" && kind != "traffic_signals" && kind != "crossing") continue;
    const auto on = road_of_node_.find(id);
    if (on == road_of_node_.end())
      fail("node", id, "highway", "must be a node of a road way", kind);
    add_road_node(node, *map_.road(on->second.first), on->second.second);
  }
  for (const auto& [id, node] : data_.nodes)
    for (const char* key : {"zeus:green", "zeus:yellow", "zeus:red", "zeus:offset", "zeus:mode"})
      if (node.tags.contains(key) &&
          (!node.tags.contains("highway") || node.tags.at("highway") != "traffic_signals"))
        fail("node", id, key, "only for highway=traffic_signals", node.tags.at(key));
  return std::move(map_);
}

Map read(osmium::io::File file, const std::string& source) {
  Collector data;
  osmium::io::Header header;
  try {
    osmium::io::Reader reader{file, osmium::osm_entity_bits::node | osmium::osm_entity_bits::way};
    header = reader.header();
    osmium::apply(reader, data);
    reader.close();
  } catch (const osmium::xml_error& e) {
    throw MapError(source + ":" + std::to_string(e.line) + ":" + std::to_string(e.column) + ": " +
                   e.error_string);
  } catch (const std::exception& e) {
    throw MapError(source + ": " + e.what());
  }
  return Interpreter(source, data).run(header);
}

}  // namespace

Map load_map(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path)) throw MapError(path.string() + ": no such map file");
  return read(osmium::io::File{path.string()}, path.string());
}

Map parse_map_xml(const std::string& xml, const std::string& source_name) {
  return read(osmium::io::File{xml.data(), xml.size(), "osm"}, source_name);
}

}  // namespace zeus::sim_world
