#include "api/json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "filter/gridref.hpp"
#include "tests/api/fixtures.hpp"

namespace plans::api {
namespace {

using test::sample_snapshot;

std::set<std::string> keys(const Json& j) {
  std::set<std::string> k;
  for (const auto& [key, value] : j.items()) k.insert(key);
  return k;
}

void expect_has(const Json& j, std::initializer_list<const char*> want) {
  for (const char* k : want) EXPECT_TRUE(j.contains(k)) << "missing " << k << " in " << j.dump();
}

TEST(PositionJson, ContractKeysAndValuesAt65North) {
  const auto j = position_json(sample_snapshot(65.0, 27.0));  // zone 35's central meridian
  expect_has(j, {"time", "lat_deg", "lon_deg", "height_m", "heading_deg", "speed_mps", "speed_kmh",
                 "sigma", "utm", "gyro_mode", "status", "last_fix_age_s"});
  EXPECT_FALSE(j.contains("ups"));
  EXPECT_EQ(j["time"], "2026-01-02T03:04:05.678Z");
  EXPECT_NEAR(j["lat_deg"].get<double>(), 65.0, 1e-12);
  EXPECT_NEAR(j["lon_deg"].get<double>(), 27.0, 1e-12);
  EXPECT_DOUBLE_EQ(j["height_m"].get<double>(), 123.5);
  EXPECT_NEAR(j["heading_deg"].get<double>(), 90.0, 1e-12);
  EXPECT_DOUBLE_EQ(j["speed_mps"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(j["speed_kmh"].get<double>(), 36.0);
  EXPECT_EQ(keys(j["sigma"]),
            (std::set<std::string>{"north_m", "east_m", "height_m", "heading_deg"}));
  EXPECT_DOUBLE_EQ(j["sigma"]["north_m"].get<double>(), 12.0);
  EXPECT_DOUBLE_EQ(j["sigma"]["east_m"].get<double>(), 13.0);
  EXPECT_DOUBLE_EQ(j["sigma"]["height_m"].get<double>(), 14.0);
  EXPECT_NEAR(j["sigma"]["heading_deg"].get<double>(), 0.5, 1e-12);
  EXPECT_EQ(keys(j["utm"]),
            (std::set<std::string>{"zone", "hemisphere", "easting_m", "northing_m"}));
  EXPECT_EQ(j["utm"]["zone"], 35);
  EXPECT_EQ(j["utm"]["hemisphere"], "N");
  EXPECT_NEAR(j["utm"]["easting_m"].get<double>(), 500000.0, 1e-6);  // on the central meridian
  // k0 × the WGS84 meridian arc from the equator to 65°N (7 211 339.1 m).
  EXPECT_NEAR(j["utm"]["northing_m"].get<double>(), 0.9996 * 7211339.1, 0.5);
  EXPECT_EQ(j["gyro_mode"], "gyrocompass");
  EXPECT_EQ(j["status"], "degraded");
  EXPECT_DOUBLE_EQ(j["last_fix_age_s"].get<double>(), 42.5);
}

TEST(PositionJson, GridMatchesGridref) {
  const auto j = position_json(sample_snapshot(65.0, 25.5));
  const auto g = gridref::to_grid(j["lat_deg"].get<double>(), j["lon_deg"].get<double>());
  EXPECT_EQ(j["utm"]["zone"], g.zone);
  EXPECT_DOUBLE_EQ(j["utm"]["easting_m"].get<double>(), g.easting_m);
  EXPECT_DOUBLE_EQ(j["utm"]["northing_m"].get<double>(), g.northing_m);
  EXPECT_EQ(j["mgrs"], g.mgrs);
}

TEST(PositionJson, UpsBeyond84North) {
  const auto j = position_json(sample_snapshot(85.0, 30.0));
  EXPECT_FALSE(j.contains("utm"));
  ASSERT_TRUE(j.contains("ups")) << j.dump();
  EXPECT_EQ(keys(j["ups"]), (std::set<std::string>{"hemisphere", "easting_m", "northing_m"}));
  EXPECT_EQ(j["ups"]["hemisphere"], "N");
  // North polar stereographic: E − 2e6 = ρ sin λ, 2e6 − N = ρ cos λ, ρ = 555 457.39 m at 85°
  // (2 a k0 t / √((1+e)^(1+e) (1−e)^(1−e)), k0 = 0.994).
  const double de = j["ups"]["easting_m"].get<double>() - 2e6;
  const double dn = 2e6 - j["ups"]["northing_m"].get<double>();
  EXPECT_NEAR(std::atan2(de, dn) * 180.0 / M_PI, 30.0, 1e-9);
  EXPECT_NEAR(std::hypot(de, dn), 555457.39, 0.01);
}

TEST(PositionJson, SouthernUtmAndUps) {
  const auto utm = position_json(sample_snapshot(-33.9, 18.4));
  EXPECT_EQ(utm["utm"]["hemisphere"], "S");
  EXPECT_EQ(utm["utm"]["zone"], 34);
  const auto ups = position_json(sample_snapshot(-80.5, 0.0));
  EXPECT_EQ(ups["ups"]["hemisphere"], "S");
}

TEST(PositionJson, HeadingAndLongitudeAreWrapped) {
  auto s = sample_snapshot(65.0, 25.0);
  s.solution.heading_rad = -0.5 * geodesy::deg;
  s.solution.position.lon_rad = (360.0 + 25.0) * geodesy::deg;
  auto j = position_json(s);
  EXPECT_NEAR(j["heading_deg"].get<double>(), 359.5, 1e-9);
  EXPECT_NEAR(j["lon_deg"].get<double>(), 25.0, 1e-9);
  s.solution.heading_rad = -1e-18;  // would print 360 without the guard
  s.solution.position.lon_rad = geodesy::pi;
  j = position_json(s);
  EXPECT_GE(j["heading_deg"].get<double>(), 0.0);
  EXPECT_LT(j["heading_deg"].get<double>(), 360.0);
  EXPECT_DOUBLE_EQ(j["lon_deg"].get<double>(), -180.0);
  EXPECT_DOUBLE_EQ(heading_deg_0_360(7.0 * geodesy::pi), 180.0);
}

TEST(PositionJson, UnknownTimeAndNoFixAreNull) {
  auto s = sample_snapshot(65.0, 25.0);
  s.time.reset();
  s.last_fix_age_s.reset();
  const auto j = position_json(s);
  EXPECT_TRUE(j["time"].is_null());
  EXPECT_TRUE(j["last_fix_age_s"].is_null());
}

TEST(PositionJson, ADivergedSolutionStillReportsItsStatus) {
  auto s = sample_snapshot(65.0, 25.0);
  s.solution.position.lat_rad = std::numeric_limits<double>::quiet_NaN();
  s.health = bus::Health::fault;
  const auto j = position_json(s);
  EXPECT_TRUE(j["lat_deg"].is_number());  // NaN in the tree, null once written
  EXPECT_EQ(Json::parse(j.dump())["lat_deg"], nullptr);
  EXPECT_FALSE(j.contains("utm"));
  EXPECT_FALSE(j.contains("ups"));
  EXPECT_EQ(j["status"], "fault");
}

TEST(GyroModeName, AllModes) {
  EXPECT_EQ(name(nav::GyroMode::off), "off");
  EXPECT_EQ(name(nav::GyroMode::settling), "settling");
  EXPECT_EQ(name(nav::GyroMode::gyrocompass), "gyrocompass");
  EXPECT_EQ(name(nav::GyroMode::directional), "directional");
}

TEST(StateJson, NamesVectorAndCovariance) {
  auto s = sample_snapshot(65.0, 25.0);
  s.gyro_mode = nav::GyroMode::directional;
  const auto j = state_json(s);
  expect_has(j, {"time", "states", "x", "P", "gyro_mode"});
  EXPECT_EQ(j["time"], "2026-01-02T03:04:05.678Z");
  ASSERT_EQ(j["states"].size(), 8u);
  EXPECT_EQ(j["states"][0], "map_height_m");
  EXPECT_EQ(j["states"][7], "east_m");
  ASSERT_EQ(j["x"].size(), 8u);
  ASSERT_EQ(j["P"].size(), 8u);
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(j["states"][i], bus::kStateNames[static_cast<std::size_t>(i)]);
    EXPECT_DOUBLE_EQ(j["x"][i].get<double>(), i + 0.5);
    ASSERT_EQ(j["P"][i].size(), 8u);
    // Row-major: P[i] is row i.
    for (int c = 0; c < 8; ++c) EXPECT_DOUBLE_EQ(j["P"][i][c].get<double>(), 10.0 * i + c);
  }
  EXPECT_EQ(j["gyro_mode"], "directional");
  EXPECT_DOUBLE_EQ(j["bus_time_s"].get<double>(), 4321.25);
}

TEST(HealthJson, SensorsInContractNamesAndAdditions) {
  const auto j = health_json(sample_snapshot(65.0, 25.0));
  EXPECT_EQ(j["status"], "degraded");
  EXPECT_EQ(keys(j["sensors"]), (std::set<std::string>{"odometer", "gyro", "fluxvalve", "mag3",
                                                       "attitude", "baro", "receiver"}));
  const char* order[] = {"odometer", "gyro", "fluxvalve", "mag3", "attitude", "baro", "receiver"};
  for (int i = 0; i < 7; ++i) {
    const auto& h = j["sensors"][order[i]];
    EXPECT_EQ(keys(h), (std::set<std::string>{"last_age_s", "rate_hz", "frames", "errors"}));
    EXPECT_DOUBLE_EQ(h["rate_hz"].get<double>(), 10.0 + i) << order[i];
    EXPECT_EQ(h["frames"].get<unsigned>(), 1000u + static_cast<unsigned>(i)) << order[i];
    EXPECT_EQ(h["errors"].get<unsigned>(), static_cast<unsigned>(i)) << order[i];
    if (i == 3) {
      EXPECT_TRUE(h["last_age_s"].is_null());
    } else {
      EXPECT_DOUBLE_EQ(h["last_age_s"].get<double>(), 0.125 * i) << order[i];
    }
  }
  EXPECT_EQ(j["problems"], Json::array({"mag3 silent for 12.0 s"}));
  EXPECT_EQ(j["bus"]["delivered"], 5000);
  EXPECT_EQ(j["bus"]["overflow"], 1);
  EXPECT_EQ(j["bus"]["reordered"], 2);
  EXPECT_EQ(j["bus"]["late"], 3);
  EXPECT_EQ(j["fusion"].size(), 8u);  // with the operator's manual fixes
  EXPECT_TRUE(j["fusion"].contains("manual"));
  EXPECT_EQ(j["fusion"]["map_baro"]["accepted"], 100);
  EXPECT_EQ(j["fusion"]["gnss_velocity"]["accepted"], 106);
  EXPECT_EQ(j["fusion"]["gnss_velocity"]["rejected"], 6);
  EXPECT_DOUBLE_EQ(j["fusion"]["transit"]["last_innovation"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["fusion"]["transit"]["last_test_ratio"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["inputs"]["odometer"]["last_s"].get<double>(), 4321.0);
  EXPECT_TRUE(j["inputs"]["gyro"]["last_s"].is_null());
  EXPECT_EQ(j["inputs"]["gnss"]["stale"], true);
  EXPECT_EQ(j["inputs"]["odometer"]["stale"], false);
  EXPECT_EQ(j["gyro_settled"], false);
  EXPECT_EQ(j["dg_fallback"], true);
  EXPECT_EQ(j["magnetic_deweighted"], true);
  EXPECT_EQ(j["odometer_invalid"], true);
  EXPECT_EQ(j["dg_resets"], 7);
}

TEST(HealthJson, TheLinksCountersAreShown) {
  auto s = sample_snapshot(65.0, 25.0);
  s.links.can = {"up", 2, 1, 37, 0};
  const auto j = health_json(s);
  EXPECT_EQ(j["links"]["can"]["state"], "up");
  EXPECT_EQ(j["links"]["can"]["connects"], 2);
  EXPECT_EQ(j["links"]["can"]["losses"], 1);
  EXPECT_EQ(j["links"]["can"]["kernel_drops"], 37);
  EXPECT_EQ(j["links"]["receiver"]["state"], "off");  // not configured
  EXPECT_EQ(j["links"]["receiver"]["write_drops"], 0);
}

TEST(HealthJson, TheOutputsForOtherVehicleSoftwareAreLinksToo) {
  auto s = sample_snapshot(65.0, 25.0);
  s.links.gpsd_out.state = "listening";
  s.links.gpsd_out.port = 2948;
  s.links.gpsd_out.clients = 3;
  s.links.gpsd_out.connections = 5;
  s.links.gpsd_out.messages_sent = 1234;
  s.links.gpsd_out.drops = 1;
  s.links.gpsd_out.refused = 2;
  const auto j = health_json(s);
  EXPECT_EQ(j["links"]["gpsd_out"], (Json{{"state", "listening"}, {"port", 2948}, {"clients", 3}, {"connections", 5},
                                          {"messages_sent", 1234}, {"drops", 1}, {"refused", 2}}));
  EXPECT_EQ(j["links"]["nmea_out"]["state"], "off");  // not enabled
  EXPECT_EQ(j["links"]["nmea_out"]["port"], 0);
  EXPECT_TRUE(j["links"].contains("can") && j["links"].contains("receiver")) << "the existing shape is kept";
}

TEST(HealthJson, APacedReplaysRefusalsByFileAndReasonAndOnlyThen) {
  auto s = sample_snapshot(65.0, 25.0);
  EXPECT_FALSE(health_json(s).contains("replay")) << "live: no replay object";
  bus::ReplayStatus r;
  r.dir = "/tmp/session";
  r.pace = 10;
  r.session_s = 42.5;
  r.files["can.log"].lines = 1000;
  r.files["can.log"].refused = {{"unreadable candump line", 2}, {"timestamp goes back", 1}};
  r.files["can.log"].rejected = {{"bad CRC", 4}};
  r.files["nmea.log"].lines = 50;
  s.replay = r;
  const auto j = health_json(s)["replay"];
  EXPECT_EQ(keys(j), (std::set<std::string>{"dir", "pace", "finished", "session_s", "refused_total", "files"}));
  EXPECT_EQ(j["dir"], "/tmp/session");
  EXPECT_EQ(j["pace"], 10.0);
  EXPECT_EQ(j["finished"], false);
  EXPECT_EQ(j["session_s"], 42.5);
  EXPECT_EQ(j["refused_total"], 3);
  const auto& can = j["files"]["can.log"];
  EXPECT_EQ(keys(can), (std::set<std::string>{"lines", "refused", "refused_total", "rejected", "rejected_total"}));
  EXPECT_EQ(can["lines"], 1000);
  EXPECT_EQ(can["refused"]["unreadable candump line"], 2);
  EXPECT_EQ(can["refused"]["timestamp goes back"], 1);
  EXPECT_EQ(can["refused_total"], 3);
  EXPECT_EQ(can["rejected"]["bad CRC"], 4);
  EXPECT_EQ(can["rejected_total"], 4);
  EXPECT_EQ(j["files"]["nmea.log"]["refused"], Json::object());
  EXPECT_EQ(j["files"]["nmea.log"]["refused_total"], 0);
}

TEST(HealthJson, StatusNames) {
  auto s = sample_snapshot(65.0, 25.0);
  s.health = bus::Health::ok;
  EXPECT_EQ(health_json(s)["status"], "ok");
  s.health = bus::Health::fault;
  EXPECT_EQ(health_json(s)["status"], "fault");
}

TEST(TrackJson, PointsAndNextSince) {
  TrackPage page;
  page.points = test::sample_track(3);
  auto j = track_json(page);
  ASSERT_EQ(j["points"].size(), 3u);
  EXPECT_EQ(j["count"], 3);
  EXPECT_FALSE(j.contains("next_since"));
  const auto& p = j["points"][2];
  EXPECT_EQ(keys(p), (std::set<std::string>{"time", "lat_deg", "lon_deg", "height_m", "heading_deg",
                                            "speed_mps", "sigma_north_m", "sigma_east_m"}));
  EXPECT_EQ(p["time"], "2026-01-02T03:04:07.678Z");
  EXPECT_DOUBLE_EQ(p["lat_deg"].get<double>(), 65.0002);
  EXPECT_DOUBLE_EQ(p["lon_deg"].get<double>(), 25.0004);
  EXPECT_DOUBLE_EQ(p["height_m"].get<double>(), 102.0);
  EXPECT_DOUBLE_EQ(p["heading_deg"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(p["speed_mps"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(p["sigma_north_m"].get<double>(), 12.0);
  EXPECT_DOUBLE_EQ(p["sigma_east_m"].get<double>(), 22.0);
  page.next_since = test::sample_time();
  j = track_json(page);
  EXPECT_EQ(j["next_since"], "2026-01-02T03:04:05.678901Z");  // exact, to start the next page
  EXPECT_EQ(track_json(TrackPage{})["points"], Json::array());
}

TEST(ErrorJson, OneKey) {
  EXPECT_EQ(error_json("no solution yet").dump(), R"({"error":"no solution yet"})");
}

}  // namespace
}  // namespace plans::api
