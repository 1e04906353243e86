// outputs/gpsd_json: the objects as gpsd sends them (gpsd_json(5)), the 95 % error estimates, no
// nulls, and the request lines gpsd's clients send.
#include <gtest/gtest.h>

#include "outputs/gpsd_json.hpp"
#include "tests/outputs/snapshot_fixture.hpp"

namespace plans::outputs::gpsd {
namespace {

using test::navigating;

TEST(GpsdJson, VersionIsProtocolThree) {
  const Json v = version("0.1.0", "plansd 0.1.0");
  EXPECT_EQ(line(v), "{\"class\":\"VERSION\",\"release\":\"0.1.0\",\"rev\":\"plansd 0.1.0\",\"proto_major\":3,"
                     "\"proto_minor\":14}\r\n");
}

TEST(GpsdJson, TpvOfANavigatingSolution) {
  const bus::Snapshot s = navigating(69.65, 18.95);
  const Json t = tpv(output_fix(&s));
  EXPECT_EQ(t["class"], "TPV");
  EXPECT_EQ(t["device"], "plansd");
  EXPECT_EQ(t["mode"], 3);
  EXPECT_EQ(t["status"], 6);
  EXPECT_EQ(t["time"], "2026-12-18T10:11:12.345Z");
  EXPECT_DOUBLE_EQ(t["lat"].get<double>(), 69.65);
  EXPECT_DOUBLE_EQ(t["lon"].get<double>(), 18.95);
  EXPECT_DOUBLE_EQ(t["altMSL"].get<double>(), 123.4);
  EXPECT_NEAR(t["track"].get<double>(), 90, 1e-9);
  EXPECT_DOUBLE_EQ(t["speed"].get<double>(), 10);
  // 95 %: 1.96σ on one axis, 2.4477σ for a circle (σ = rms of σn 3 and σe 4).
  EXPECT_NEAR(t["epx"].get<double>(), 1.96 * 4, 1e-3);
  EXPECT_NEAR(t["epy"].get<double>(), 1.96 * 3, 1e-3);
  EXPECT_NEAR(t["eph"].get<double>(), 2.4477 * std::sqrt(12.5), 1e-3);
  EXPECT_NEAR(t["epv"].get<double>(), 1.96 * 5, 1e-3);
  EXPECT_EQ(line(t).substr(line(t).size() - 3), "}\r\n");
}

TEST(GpsdJson, DeadReckoningIsStatusFive) {
  bus::Snapshot s = navigating(69.65, 18.95);
  s.last_gnss_fix_age_s = 61;
  EXPECT_EQ(tpv(output_fix(&s))["status"], 5);
  s.last_gnss_fix_age_s.reset();
  EXPECT_EQ(tpv(output_fix(&s))["status"], 5);
}

TEST(GpsdJson, UnknownValuesAreLeftOutNeverNull) {
  bus::Snapshot s = navigating(69.65, 18.95);
  s.solution.position.height_m = std::nan("");
  s.solution.sigma_east_m = std::numeric_limits<double>::infinity();
  Json t = tpv(output_fix(&s));
  EXPECT_EQ(t["mode"], 2) << "no height: a 2-D fix";
  EXPECT_FALSE(t.contains("altMSL"));
  EXPECT_FALSE(t.contains("epx"));
  EXPECT_FALSE(t.contains("eph"));
  EXPECT_FALSE(t.contains("epv"));
  EXPECT_EQ(line(t).find("null"), std::string::npos) << line(t);

  s.initialised = false;
  t = tpv(output_fix(&s));
  EXPECT_EQ(t, (Json{{"class", "TPV"}, {"device", "plansd"}, {"mode", 1}, {"time", "2026-12-18T10:11:12.345Z"}}));
  EXPECT_FALSE(att(output_fix(&s)));
  EXPECT_EQ(tpv(output_fix(nullptr)), (Json{{"class", "TPV"}, {"device", "plansd"}, {"mode", 1}}));
}

TEST(GpsdJson, PolesAndTheAntimeridian) {
  for (const auto& [lat, lon] : {std::pair{90.0, 0.0}, {-90.0, 45.0}, {10.0, 180.0}, {-10.0, -180.0}}) {
    const bus::Snapshot s = navigating(lat, lon);
    const Json t = tpv(output_fix(&s));
    EXPECT_DOUBLE_EQ(t["lat"].get<double>(), lat);
    EXPECT_EQ(t["lon"].get<double>(), lon == 180.0 ? -180.0 : lon) << "lon in [-180, 180) as /position";
  }
}

TEST(GpsdJson, AttCarriesTheHeading) {
  const bus::Snapshot s = navigating(69.65, 18.95, 271.25);
  const auto a = att(output_fix(&s));
  ASSERT_TRUE(a);
  EXPECT_EQ((*a)["class"], "ATT");
  EXPECT_EQ((*a)["time"], "2026-12-18T10:11:12.345Z");
  EXPECT_NEAR((*a)["heading"].get<double>(), 271.25, 1e-9);
}

TEST(GpsdJson, WatchDevicesPoll) {
  EXPECT_EQ(line(watch(Watch{true, true, false})),
            "{\"class\":\"WATCH\",\"enable\":true,\"json\":true,\"nmea\":false,\"raw\":0,\"scaled\":false,"
            "\"timing\":false,\"split24\":false,\"pps\":false}\r\n");
  const Json d = devices(test::utc(2026, 1, 2, 3, 4, 5));
  EXPECT_EQ(d["class"], "DEVICES");
  ASSERT_EQ(d["devices"].size(), 1u);
  EXPECT_EQ(d["devices"][0]["class"], "DEVICE");
  EXPECT_EQ(d["devices"][0]["path"], "plansd");
  EXPECT_EQ(d["devices"][0]["activated"], "2026-01-02T03:04:05.000Z");
  EXPECT_FALSE(devices(std::nullopt)["devices"][0].contains("activated"));
  const bus::Snapshot s = navigating(69.65, 18.95);
  const Json p = poll(output_fix(&s), true);
  EXPECT_EQ(p["class"], "POLL");
  EXPECT_EQ(p["active"], 1);
  ASSERT_EQ(p["tpv"].size(), 1u);
  EXPECT_EQ(p["tpv"][0]["class"], "TPV");
  EXPECT_TRUE(p["sky"].is_array());
  EXPECT_EQ(poll(output_fix(nullptr), false)["active"], 0);
  EXPECT_TRUE(poll(output_fix(nullptr), false)["tpv"].empty());
}

TEST(GpsdRequest, ParsesWhatGpsdClientsSend) {
  Parsed p = parse_request("?WATCH={\"enable\":true,\"json\":true};");
  ASSERT_EQ(p.commands.size(), 1u);
  EXPECT_FALSE(p.error);
  EXPECT_EQ(p.commands[0].name, "WATCH");
  ASSERT_TRUE(p.commands[0].argument);
  EXPECT_EQ((*p.commands[0].argument)["enable"], true);

  p = parse_request("?POLL;?DEVICES;?VERSION;\r");
  ASSERT_EQ(p.commands.size(), 3u);
  EXPECT_EQ(p.commands[0].name, "POLL");
  EXPECT_EQ(p.commands[1].name, "DEVICES");
  EXPECT_EQ(p.commands[2].name, "VERSION");
  EXPECT_FALSE(p.commands[0].argument);

  p = parse_request("?WATCH={\"device\":\"a}b\"};");  // a brace inside a string
  ASSERT_EQ(p.commands.size(), 1u);
  EXPECT_EQ((*p.commands[0].argument)["device"], "a}b");
}

TEST(GpsdRequest, JunkIsIgnoredOrAnError) {
  EXPECT_TRUE(parse_request("").commands.empty());
  EXPECT_FALSE(parse_request("\x01\xff\xfe garbage").error) << "not a request: ignored, as gpsd does";
  EXPECT_TRUE(parse_request("\x01\xff\xfe garbage").commands.empty());
  EXPECT_TRUE(parse_request("?WATCH={\"enable\":tru;").error);
  EXPECT_TRUE(parse_request("?WATCH=[1];").error);
  EXPECT_TRUE(parse_request("?;").error);
  const Parsed p = parse_request("?POLL;junk");
  EXPECT_EQ(p.commands.size(), 1u);
  EXPECT_TRUE(p.error);
}

TEST(GpsdRequest, WatchChangesOnlyWhatIsGiven) {
  Watch w;
  EXPECT_FALSE(apply_watch(w, Json{{"enable", true}}));
  EXPECT_TRUE(w.enable);
  EXPECT_TRUE(w.json) << "enable alone means JSON";
  EXPECT_FALSE(apply_watch(w, Json{{"nmea", true}, {"json", false}}));
  EXPECT_TRUE(w.enable);
  EXPECT_TRUE(w.nmea);
  EXPECT_FALSE(w.json);
  EXPECT_FALSE(apply_watch(w, Json{{"enable", false}}));
  EXPECT_FALSE(w.enable);
  EXPECT_TRUE(apply_watch(w, Json{{"enable", "yes"}}));
}

}  // namespace
}  // namespace plans::outputs::gpsd
