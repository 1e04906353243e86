// The waypoint, route and steering documents: each position form in, every form out (UPS near the
// poles), exactly one form, bad keys named, and GPX out and back in, malformed files refused whole.
#include "api/waypoints.hpp"

#include <gtest/gtest.h>

#include <string>

#include "filter/gridref.hpp"

namespace plans::api {
namespace {

std::string error_of(const Json& body) {
  try {
    waypoint_from_json(body);
  } catch (const ApiError& e) {
    EXPECT_EQ(e.status, 400);
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << body.dump();
  return {};
}

TEST(WaypointJson, EveryFormInGivesTheSamePoint) {
  const double lat = 60.1699, lon = 24.9384;
  const auto g = gridref::to_grid(lat, lon);
  const Waypoint a = waypoint_from_json(Json{{"name", "a"}, {"lat_deg", lat}, {"lon_deg", lon}});
  const Waypoint b = waypoint_from_json(Json{{"name", "b"}, {"mgrs", gridref::to_grid(lat, lon, 8).mgrs}});
  const Waypoint c = waypoint_from_json(Json{
      {"name", "c"},
      {"utm", {{"zone", g.zone}, {"hemisphere", "N"}, {"easting_m", g.easting_m}, {"northing_m", g.northing_m}}}});
  EXPECT_NEAR(b.lat_deg, lat, 1e-6);  // 1 mm MGRS square: its centre
  EXPECT_NEAR(b.lon_deg, lon, 1e-6);
  EXPECT_NEAR(c.lat_deg, lat, 1e-9);
  EXPECT_NEAR(c.lon_deg, lon, 1e-9);
  EXPECT_EQ(a.name, "a");
  // UPS beyond 84°N, in and out.
  const auto polar = gridref::to_grid(89.9, 45);
  ASSERT_TRUE(polar.ups);
  const Waypoint p = waypoint_from_json(
      Json{{"name", "pole"}, {"ups", {{"hemisphere", "N"}, {"easting_m", polar.easting_m}, {"northing_m", polar.northing_m}}}});
  EXPECT_NEAR(p.lat_deg, 89.9, 1e-9);
  const Json out = waypoint_json(Waypoint(7, "pole", p.lat_deg, p.lon_deg));
  EXPECT_EQ(out["id"], 7);
  EXPECT_TRUE(out.contains("ups"));
  EXPECT_FALSE(out.contains("utm"));
  EXPECT_FALSE(out["ups"].contains("zone"));
  EXPECT_EQ(out["mgrs"].get<std::string>().substr(0, 1), "Z");  // UPS north, east of 0°
  const Json mid = waypoint_json(a);
  EXPECT_EQ(mid["utm"]["zone"], 35);
  EXPECT_EQ(mid["utm"]["hemisphere"], "N");
  EXPECT_TRUE(mid.contains("mgrs"));
  // Longitude 180 is stored as −180.
  EXPECT_EQ(waypoint_from_json(Json{{"name", "x"}, {"lat_deg", 0}, {"lon_deg", 180}}).lon_deg, -180.0);
}

TEST(WaypointJson, BadBodiesAreNamed) {
  EXPECT_NE(error_of(Json{{"name", "x"}}).find("exactly one form"), std::string::npos);
  EXPECT_NE(error_of(Json{{"name", "x"}, {"lat_deg", 1}, {"lon_deg", 2}, {"mgrs", "33UXP0500"}}).find("got lat_deg/lon_deg, mgrs"),
            std::string::npos);
  EXPECT_NE(error_of(Json{{"lat_deg", 1}, {"lon_deg", 2}}).find("name"), std::string::npos);
  EXPECT_NE(error_of(Json{{"name", ""}, {"lat_deg", 1}, {"lon_deg", 2}}).find("name"), std::string::npos);
  EXPECT_NE(error_of(Json{{"name", "x"}, {"lat_deg", 91}, {"lon_deg", 2}}).find("lat_deg: 91"), std::string::npos);
  EXPECT_NE(error_of(Json{{"name", "x"}, {"lat_deg", 1}}).find("lon_deg"), std::string::npos);
  EXPECT_NE(error_of(Json{{"name", "x"}, {"lat_deg", 1}, {"lon_deg", 2}, {"colour", "red"}}).find("colour"),
            std::string::npos);
  EXPECT_NE(error_of(Json{{"name", "x"}, {"mgrs", "not a grid"}}).find("mgrs:"), std::string::npos);
  EXPECT_NE(error_of(Json{{"name", "x"}, {"utm", {{"zone", 61}, {"hemisphere", "N"}, {"easting_m", 5e5}, {"northing_m", 1e6}}}})
                .find("utm.zone"),
            std::string::npos);
  EXPECT_NE(error_of(Json{{"name", "x"}, {"utm", {{"zone", 33}, {"hemisphere", "X"}, {"easting_m", 5e5}, {"northing_m", 1e6}}}})
                .find("utm.hemisphere"),
            std::string::npos);
  EXPECT_NE(error_of(Json{{"name", "x"}, {"utm", {{"zone", 33}, {"hemisphere", "N"}, {"easting_m", 5e5}}}}).find("utm.northing_m"),
            std::string::npos);
  EXPECT_NE(error_of(Json{{"name", "x"}, {"ups", {{"hemisphere", "N"}, {"easting_m", 1}, {"northing_m", 1}}}}).find("ups:"),
            std::string::npos);  // outside the UPS area
}

TEST(RouteJson, DefaultsLimitsAndErrors) {
  Route r = route_from_json(Json{{"waypoints", {3, 4, 5}}});
  EXPECT_EQ(r.active_leg, 0);
  EXPECT_EQ(r.arrival_radius_m, 50.0);
  EXPECT_EQ(r.legs(), 2);
  r = route_from_json(Json{{"waypoints", {3, 4, 5}}, {"active_leg", 2}, {"arrival_radius_m", 10}});
  const Json j = route_json(r);
  EXPECT_EQ(j["waypoints"], Json({3, 4, 5}));
  EXPECT_EQ(j["done"], true);
  EXPECT_EQ(route_from_json(Json{{"waypoints", Json::array()}}).legs(), 0);
  auto message = [](const Json& body) {
    try {
      route_from_json(body);
    } catch (const ApiError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(Json{{"waypoints", {3}}}).find("at least two"), std::string::npos);
  EXPECT_NE(message(Json{{"waypoints", {3, "b"}}}).find("waypoints[1]"), std::string::npos);
  EXPECT_NE(message(Json{{"waypoints", {3, 3}}}).find("waypoints[1]"), std::string::npos);
  EXPECT_NE(message(Json{{"waypoints", {3, 4}}, {"active_leg", 2}}).find("active_leg"), std::string::npos);
  EXPECT_NE(message(Json{{"waypoints", {3, 4}}, {"arrival_radius_m", 0}}).find("arrival_radius_m"), std::string::npos);
  EXPECT_NE(message(Json::object()).find("waypoints"), std::string::npos);
}

TEST(SteerJson, TheContractsKeys) {
  steer::Guidance g;
  g.distance_m = 1000, g.bearing_deg = 90, g.desired_heading_deg = 88, g.course_deviation_deg = NAN;
  g.bow_tie = steer::bow_tie(-12);
  const Json j = steer_json(1, Waypoint(1, "a", 0, 0), Waypoint(2, "b", 0, 1), g, 50, nullptr);
  for (const char* key : {"leg", "distance_m", "bearing_deg", "desired_heading_deg", "course_deviation_deg",
                          "cross_track_m", "eta_s", "bow_tie"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["leg"]["to"]["name"], "b");
  EXPECT_TRUE(j["course_deviation_deg"].is_null());
  EXPECT_TRUE(j["eta_s"].is_null());
  EXPECT_EQ(j["bow_tie"]["steer"], "right");
  EXPECT_EQ(j["bow_tie"]["level"], 3);
  EXPECT_TRUE(no_leg_json()["leg"].is_null());
}

TEST(WaypointGpx, OutAndBackInKeepsNamesAndPositions) {
  const std::vector<Waypoint> list = {Waypoint(1, "Bridge & <ford>", 60.123456789, 24.5),
                                      Waypoint(2, "Pole \"camp\"", 89.9, -179.999), Waypoint(3, "Ö-säätiö", -45, 170)};
  const std::string gpx = waypoints_gpx(list);
  EXPECT_NE(gpx.find("<gpx version=\"1.1\""), std::string::npos);
  EXPECT_NE(gpx.find("&amp; &lt;ford&gt;"), std::string::npos);
  const auto back = waypoints_from_gpx(gpx);
  ASSERT_EQ(back.size(), list.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    EXPECT_EQ(back[i].name, list[i].name);
    EXPECT_NEAR(back[i].lat_deg, list[i].lat_deg, 1e-9);
    EXPECT_NEAR(back[i].lon_deg, list[i].lon_deg, 1e-9);
  }
  // GPX 1.0, no namespace, a wpt without a name, tracks left out.
  const auto other = waypoints_from_gpx(
      "<?xml version=\"1.0\"?>\n<gpx version=\"1.0\"><wpt lat=\"1.5\" lon=\"2.5\"/><trk><trkseg><trkpt lat=\"3\" "
      "lon=\"4\"/></trkseg></trk><wpt lat=\"-1\" lon=\"-2\"><name>b</name></wpt></gpx>");
  ASSERT_EQ(other.size(), 2u);
  EXPECT_EQ(other[0].name, "WPT 1");
  EXPECT_EQ(other[1].name, "b");
}

TEST(WaypointGpx, MalformedFilesAreNamed) {
  auto message = [](const std::string& doc) {
    try {
      waypoints_from_gpx(doc);
    } catch (const ApiError& e) {
      EXPECT_EQ(e.status, 400);
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("<?xml version=\"1.0\"?>\n<gpx>\n<wpt lat=\"1\" lon=\"2\">\n</wpx>\n</gpx>").find("line 4: </wpx>"),
            std::string::npos);
  EXPECT_NE(message("hello").find("no <gpx>"), std::string::npos);
  EXPECT_NE(message("").find("not well-formed"), std::string::npos);
  EXPECT_NE(message("<gpx></gpx>").find("no <wpt>"), std::string::npos);
  EXPECT_NE(message("<gpx><wpt lat=\"1\" lon=\"2\"/><wpt lat=\"95\" lon=\"2\"/></gpx>").find("wpt 2: lat 95"),
            std::string::npos);
  EXPECT_NE(message("<gpx><wpt lon=\"2\"/></gpx>").find("wpt 1: no lat"), std::string::npos);
  EXPECT_NE(message("<gpx><wpt lat=\"x\" lon=\"2\"/></gpx>").find("not a number"), std::string::npos);
}

}  // namespace
}  // namespace plans::api
