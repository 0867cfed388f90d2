// The shipped town read through libosmium, and the errors bad map input gets.
#include "zeus/sim_world/map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace zeus::sim_world {
namespace {

const std::filesystem::path kTown =
    std::filesystem::path(ZEUS_SOURCE_DIR) / "hal/sim/world/data/town.osm";

const Road& road(const Map& map, std::int64_t id) {
  const Road* r = map.road(id);
  EXPECT_NE(r, nullptr) << "way " << id;
  return *r;
}

TEST(SimWorldMap, TownRoadsSitOnWholeMetresOfTheOrigin) {
  const Map map = load_map(kTown);
  EXPECT_DOUBLE_EQ(map.origin.lat_deg, 43.6629);
  EXPECT_DOUBLE_EQ(map.origin.alt_hae_m, 76.0);
  const Road& king = road(map, 101);
  EXPECT_EQ(king.name, "King Street");
  ASSERT_GE(king.centre.size(), 2u);
  EXPECT_NEAR(king.centre.front().x, -200.0, 0.02);
  EXPECT_NEAR(king.centre.front().y, 0.0, 0.02);
  const Road& queen = road(map, 104);
  EXPECT_NEAR(queen.centre.back().x, -100.0, 0.02);
  EXPECT_NEAR(queen.centre.back().y, 150.0, 0.02);
}

TEST(SimWorldMap, TwoLaneRoadsHaveRightHandLaneCentrelines) {
  const Map map = load_map(kTown);
  const Road& king = road(map, 101);  // runs east
  ASSERT_EQ(king.lane_centrelines.size(), 2u);
  const Lane& east = king.lane_centrelines[0];
  const Lane& west = king.lane_centrelines[1];
  EXPECT_TRUE(east.forward);
  EXPECT_FALSE(west.forward);
  EXPECT_NEAR(east.width_m, 3.5, 1e-9);
  // Eastbound drives on the south half, westbound on the north half, each in driving order.
  EXPECT_NEAR(east.centre.front().y, -1.75, 0.03);
  EXPECT_LT(east.centre.front().x, east.centre.back().x);
  EXPECT_NEAR(west.centre.front().y, 1.75, 0.03);
  EXPECT_GT(west.centre.front().x, west.centre.back().x);
}

TEST(SimWorldMap, StopLinesSignsLightsCrosswalkParkingAndZones) {
  const Map map = load_map(kTown);
  // All-way stop at the origin: four approaches, a sign and a line for each.
  int stop_lines = 0;
  for (const StopLine& line : map.stop_lines)
    if (line.control == StopControl::kStopSign) ++stop_lines;
  EXPECT_EQ(stop_lines, 4);
  EXPECT_EQ(map.stop_signs.size(), 4u);
  // The eastbound stop line on King is at x = -12, across the south half.
  bool found = false;
  for (const StopLine& line : map.stop_lines)
    if (line.node_id == 5) {
      found = true;
      EXPECT_NEAR(line.a.x, -12, 0.02);
      EXPECT_NEAR(line.a.y, 0, 0.02);
      EXPECT_NEAR(line.b.y, -3.5, 0.02);
      EXPECT_NEAR(line.travel.x, 1, 1e-6);
    }
  EXPECT_TRUE(found);
  // Queen/King signals (timed, Queen offset 24 s) and Spadina's flashing ones.
  int timed = 0, flashing = 0;
  for (const TrafficLightSpec& light : map.lights) {
    if (light.mode == LightMode::kTimed) ++timed;
    if (light.mode == LightMode::kFlashingRed || light.mode == LightMode::kFlashingYellow)
      ++flashing;
    if (light.node_id == 15) {
      EXPECT_DOUBLE_EQ(light.offset_s, 24);
    }
  }
  EXPECT_EQ(timed, 4);
  EXPECT_EQ(flashing, 4);
  ASSERT_EQ(map.crosswalks.size(), 1u);
  EXPECT_NEAR(map.crosswalks[0].centre.x, 60, 0.02);
  EXPECT_DOUBLE_EQ(map.crosswalks[0].width_m, 3);
  ASSERT_EQ(map.parking_lots.size(), 1u);
  EXPECT_EQ(map.parking_lots[0].outline.size(), 5u);
  // Speed zones: 40 km/h, then 19.7 mph, then 14.8 mph along King.
  EXPECT_NEAR(map.speed_limit_at({50, -1}), 40 / 3.6, 1e-9);
  EXPECT_NEAR(map.speed_limit_at({150, -1}), 19.7 * 0.44704, 1e-9);
  EXPECT_NEAR(map.speed_limit_at({250, 1}), 14.8 * 0.44704, 1e-9);
  EXPECT_EQ(map.speed_limit_at({50, -30}), 0);  // in the parking lot, off road
  EXPECT_TRUE(map.in_tunnel({0, 100}));
  EXPECT_FALSE(map.in_tunnel({0, 40}));
}

std::string town_with(const std::string& node_tags, const std::string& way_tags) {
  return "<osm version='0.6'>"
         "<node id='1' lat='43.0' lon='-79.0'><tag k='zeus:origin' v='yes'/></node>"
         "<node id='2' lat='43.0' lon='-78.999'>" +
         node_tags +
         "</node>"
         "<node id='3' lat='43.0' lon='-78.998'/>"
         "<way id='7'><nd ref='1'/><nd ref='2'/><nd ref='3'/>"
         "<tag k='highway' v='residential'/>" +
         way_tags + "</way></osm>";
}

void expect_error(const std::string& xml, const std::string& expected) {
  try {
    parse_map_xml(xml, "bad.osm");
    ADD_FAILURE() << "no error; expected " << expected;
  } catch (const MapError& e) {
    EXPECT_EQ(std::string(e.what()), expected);
  }
}

TEST(SimWorldMap, BadInputNamesTheElementAndTag) {
  EXPECT_NO_THROW(parse_map_xml(town_with("", ""), "good.osm"));
  expect_error(town_with("", "<tag k='maxspeed' v='fast'/>"),
               "bad.osm: way 7: tag maxspeed: not a speed (50, 50 km/h, 30 mph or none) "
               "('fast')");
  expect_error(town_with("", "<tag k='lanes' v='3'/>"),
               "bad.osm: way 7: tag lanes: a two-way road needs an even lane count (or "
               "lanes:forward) ('3')");
  expect_error(town_with("<tag k='highway' v='traffic_signals'/><tag k='zeus:green' v='x'/>", ""),
               "bad.osm: node 2: tag zeus:green: not a number ('x')");
  expect_error(town_with("<tag k='highway' v='stop'/><tag k='direction' v='north'/>", ""),
               "bad.osm: node 2: tag direction: not forward, backward or both ('north')");
  expect_error(town_with("<tag k='zeus:colour' v='red'/>", ""),
               "bad.osm: node 2: tag zeus:colour: unknown zeus tag here ('red')");
  expect_error(town_with("<tag k='zeus:mode' v='timed'/>", ""),
               "bad.osm: node 2: tag zeus:mode: only for highway=traffic_signals ('timed')");
  expect_error(town_with("", "<tag k='oneway' v='sometimes'/>"),
               "bad.osm: way 7: tag oneway: not yes or no ('sometimes')");
  // A way naming a node the extract does not contain.
  std::string cut = town_with("", "");
  cut.replace(cut.find("<nd ref='3'/>"), 13, "<nd ref='9'/>");
  expect_error(cut, "bad.osm: way 7: node 9 is not in the file (cut off by the extract?)");
  // A stop sign that is not on a road.
  expect_error(
      "<osm version='0.6'><node id='1' lat='43' lon='-79'><tag k='zeus:origin' "
      "v='yes'/><tag k='highway' v='stop'/></node></osm>",
      "bad.osm: node 1: tag highway: must be a node of a road way ('stop')");
}

TEST(SimWorldMap, MalformedXmlAndMissingFilesSayWhere) {
  try {
    parse_map_xml("<osm version='0.6'>\n<node id='1' lat='43'", "broken.osm");
    ADD_FAILURE() << "no error";
  } catch (const MapError& e) {
    EXPECT_TRUE(std::string(e.what()).starts_with("broken.osm:")) << e.what();
  }
  EXPECT_THROW(load_map("/nonexistent/town.osm"), MapError);
  expect_error("<osm version='0.6'><node id='1' lat='43' lon='-79'/></osm>",
               "bad.osm: no origin: tag one node zeus:origin=yes or give <bounds>");
}

}  // namespace
}  // namespace zeus::sim_world
