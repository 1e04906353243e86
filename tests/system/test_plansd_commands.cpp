// plansd live, its receiver on a pty, taking the operator's commands over the API and plansctl: the
// start position, manual fixes gated and stored (source "manual"), the gyro and odometer modes and
// the DG reset as events, the calibrations in force; bad input, the size limit and the token.
#include "bridges/nmea/encoder.hpp"
#include "tests/system/pty.hpp"

namespace plans::system_test {
namespace {

// The receiver's end: plansd reads the slave, the test writes the master.
struct Receiver : Pty {
  void fix(double tod, double lat, double lon) const {
    nmea::Gga g;
    g.time_of_day_s = tod, g.lat_deg = lat, g.lon_deg = lon, g.fix_quality = 1, g.satellites = 9, g.hdop = 1.0;
    g.alt_msl_m = 70.0, g.geoid_sep_m = 0.0;
    nmea::Zda z;
    z.time_of_day_s = tod, z.date = nmea::Date{2026, 12, 14};
    write(nmea::encode(z) + "\r\n" + nmea::encode(g) + "\r\n");
  }
};

bool has(const std::string& text, const std::string& needle) { return text.find(needle) != std::string::npos; }

TEST(PlansdCommands, StartFixModesAndCalibrationOverTheApiAndPlansctl) {
  const auto dir = temp_dir("commands");
  Receiver rx;
  const int port = free_port();
  const std::string url = "http://127.0.0.1:" + std::to_string(port);
  const std::string token = write_token(dir);
  const std::string token_file = (dir / "api-token").string();
  write_file(dir / "plansd.toml", "[can]\nenabled = false\n[receiver]\ndevice = \"" + rx.slave_path +
                                      "\"\nbaud = 9600\n[api]\nlisten = \"127.0.0.1:" + std::to_string(port) +
                                      "\"\ntoken_file = \"" + token_file + "\"\n[storage]\ndatabase = \"" +
                                      (dir / "plans.db").string() + "\"\n");
  Plansd d(PLANSD, {"--config", (dir / "plansd.toml").string()});
  ASSERT_TRUE(d.wait_for("plansd started")) << d.log();

  // The token: none 401, a wrong one 403, both as {"error"}.
  const nlohmann::json start{{"lat_deg", 74.7}, {"lon_deg", -95.0}, {"height_m", 70.0}};
  auto r = post_json(port, "/api/v1/start", start, "");
  EXPECT_EQ(r.status, 401) << r.body;
  EXPECT_TRUE(r.json().contains("error"));
  EXPECT_EQ(post_json(port, "/api/v1/start", start, token + "x").status, 403);

  // Bad input: 400 naming the key, 415 for another content type, 413 past 64 KiB.
  r = post_json(port, "/api/v1/start", {{"lat_deg", 91.0}, {"lon_deg", -95.0}, {"height_m", 0.0}}, token);
  EXPECT_EQ(r.status, 400);
  EXPECT_TRUE(has(r.body, "lat_deg")) << r.body;
  r = post_json(port, "/api/v1/fix", {{"lat_deg", 74.7}, {"lon_deg", -95.0}}, token);
  EXPECT_EQ(r.status, 400);
  EXPECT_TRUE(has(r.body, "sigma_m")) << r.body;
  r = post_json(port, "/api/v1/fix", {{"lat_deg", 74.7}, {"lon_deg", -95.0}, {"sigma_m", 0.1}}, token);
  EXPECT_EQ(r.status, 400);
  EXPECT_TRUE(has(r.body, "sigma_m")) << r.body;
  r = post_json(port, "/api/v1/fix", {{"mgrs", "not a grid"}, {"sigma_m", 10.0}}, token);
  EXPECT_EQ(r.status, 400);
  EXPECT_TRUE(has(r.body, "mgrs")) << r.body;
  r = post_json(port, "/api/v1/fix", {{"lat_deg", 74.7}, {"lon_deg", -95.0}, {"sigma_m", 10.0}, {"time", "noon"}}, token);
  EXPECT_EQ(r.status, 400);
  EXPECT_TRUE(has(r.body, "time")) << r.body;
  r = post_json(port, "/api/v1/mode", {{"gyro_mode", "sideways"}}, token);
  EXPECT_EQ(r.status, 400);
  EXPECT_TRUE(has(r.body, "gyro_mode")) << r.body;
  r = post_json(port, "/api/v1/mode", {{"odometer_invalid", true}, {"colour", "red"}}, token);
  EXPECT_EQ(r.status, 400);
  EXPECT_TRUE(has(r.body, "colour")) << r.body;
  EXPECT_EQ(request(port, "POST", "/api/v1/fix", token, "lat=1", "text/plain").status, 415);
  EXPECT_EQ(request(port, "POST", "/api/v1/mode", token, std::string(70 * 1024, ' ')).status, 413);

  // Before a position: a DG reset is a conflict; the start starts the filter at once.
  r = post_json(port, "/api/v1/dg-reset", nlohmann::json::object(), token);
  EXPECT_EQ(r.status, 409) << r.body;
  const auto ctl_start = run({PLANSCTL, "start", "--url", url, "--token-file", token_file, "--lat", "74.7", "--lon",
                              "-95", "--height", "70", "--json"});
  ASSERT_EQ(ctl_start.status, 0) << ctl_start.output;
  EXPECT_TRUE(has(ctl_start.output, "\"started\":true")) << ctl_start.output;
  r = post_json(port, "/api/v1/start", start, token);
  EXPECT_EQ(r.status, 409);
  EXPECT_TRUE(has(r.body, "/api/v1/fix")) << r.body;
  ASSERT_TRUE(wait_json(port, "/api/v1/position", [](const nlohmann::json& j) { return j.contains("lat_deg"); }));

  // The receiver's fixes come through the pty as ever.
  for (int i = 0; i < 3; ++i) rx.fix(12 * 3600.0 + i, 74.7, -95.0);
  ASSERT_TRUE(wait_json(port, "/api/v1/fixes", [](const nlohmann::json& j) { return j["count"].get<int>() >= 1; }))
      << d.log();

  // Manual fixes: one at the estimate is accepted, one 20 km off north and east rejected by the gate; both stored.
  r = post_json(port, "/api/v1/fix", {{"lat_deg", 74.7}, {"lon_deg", -95.0}, {"sigma_m", 15.0}}, token);
  ASSERT_EQ(r.status, 200) << r.body;
  auto j = r.json();
  EXPECT_TRUE(j["accepted"].get<bool>()) << r.body;
  EXPECT_LT(j["test_ratio"].get<double>(), 1.0);
  EXPECT_TRUE(j["innovation_north_m"].is_number());
  EXPECT_TRUE(j["time"].is_string());
  const auto far = run({PLANSCTL, "fix", "--url", url, "--token-file", token_file, "--lat", "74.9", "--lon", "-94.5",
                        "--sigma", "10"});
  EXPECT_EQ(far.status, 1) << far.output;
  EXPECT_TRUE(has(far.output, "rejected: test ratio")) << far.output;
  const auto mgrs = run({PLANSCTL, "convert", "--lat", "74.7", "--lon", "-95", "--json"});
  const auto ref = nlohmann::json::parse(mgrs.output.substr(0, mgrs.output.find('\n')))["mgrs"].get<std::string>();
  r = post_json(port, "/api/v1/fix", {{"mgrs", ref}, {"sigma_m", 20.0}}, token);
  EXPECT_EQ(r.status, 200) << r.body;
  EXPECT_TRUE(r.json()["accepted"].get<bool>()) << r.body;
  r = post_json(port, "/api/v1/fix", {{"lat_deg", 74.7}, {"lon_deg", -95.0}, {"sigma_m", 15.0}, {"time", "2099-01-01T00:00:00Z"}},
                token);
  EXPECT_EQ(r.status, 400);
  EXPECT_TRUE(has(r.body, "in the future")) << r.body;
  const auto fixes = wait_json(port, "/api/v1/fixes", [](const nlohmann::json& f) {
    int manual = 0;
    for (const auto& x : f["fixes"]) manual += x["source"] == "manual";
    return manual >= 3;
  });
  ASSERT_TRUE(fixes) << d.log();
  bool rejected_manual = false, gnss = false;
  for (const auto& x : (*fixes)["fixes"]) {
    rejected_manual = rejected_manual || (x["source"] == "manual" && !x["accepted"].get<bool>());
    gnss = gnss || x["source"] == "gnss";
  }
  EXPECT_TRUE(rejected_manual) << fixes->dump();
  EXPECT_TRUE(gnss) << fixes->dump();

  // Modes: the operator's directional, a DG reset, back to the unit's (gyrocompass: reset refused),
  // odometer-invalid on; each an event.
  const auto dg = run({PLANSCTL, "mode", "--url", url, "--token-file", token_file, "--gyro", "directional", "--json"});
  ASSERT_EQ(dg.status, 0) << dg.output;
  EXPECT_TRUE(has(dg.output, "\"gyro_mode\":\"directional\"")) << dg.output;
  const auto reset = run({PLANSCTL, "mode", "dg-reset", "--url", url, "--token-file", token_file});
  EXPECT_EQ(reset.status, 0) << reset.output;
  EXPECT_TRUE(has(reset.output, "DG resets 1")) << reset.output;
  r = post_json(port, "/api/v1/mode", {{"gyro_mode", "gyrocompass"}}, token);
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["gyro_mode"], "gyrocompass");
  r = request(port, "POST", "/api/v1/dg-reset", token);  // an empty body is fine
  EXPECT_EQ(r.status, 409);
  EXPECT_TRUE(has(r.body, "needs directional mode")) << r.body;
  const auto odo = run({PLANSCTL, "mode", "--url", url, "--token-file", token_file, "--odometer-invalid", "on"});
  EXPECT_EQ(odo.status, 0) << odo.output;
  EXPECT_TRUE(has(odo.output, "odometer invalid")) << odo.output;
  const auto shown = run({PLANSCTL, "mode", "--url", url, "--json"});
  EXPECT_TRUE(has(shown.output, "\"odometer_invalid\":true")) << shown.output;
  const auto events = wait_json(port, "/api/v1/events", [](const nlohmann::json& e) {
    int operator_events = 0;
    for (const auto& x : e["events"]) operator_events += x["detail"].get<std::string>().rfind("operator: ", 0) == 0;
    return operator_events >= 5;  // start, directional, DG reset, gyrocompass, odometer-invalid
  });
  ASSERT_TRUE(events) << d.log();
  std::string kinds;
  for (const auto& x : (*events)["events"]) kinds += x["kind"].get<std::string>() + " ";
  for (const char* k : {"start_position", "mode_change", "dg_reset", "odometer_invalid"}) {
    EXPECT_TRUE(has(kinds, k)) << k << " in " << kinds;
  }

  // The calibrations in force (none entered: the configured odometer scale) and their history.
  auto cal = get_json(port, "/api/v1/calibration");
  ASSERT_TRUE(cal);
  EXPECT_TRUE((*cal)["in_force"]["magnetic"].is_null());
  EXPECT_GT((*cal)["in_force"]["odometer_scale"]["metres_per_pulse"].get<double>(), 0.0);
  EXPECT_EQ((*cal)["history"].size(), 0u);
  EXPECT_EQ(d.stop(), 0) << d.log();
  std::filesystem::remove_all(dir);
}

// The operator's modes outlive a crash and a restart: odometer-invalid mode set on drifting ice
// still holds when plansd comes back, until the operator turns it off.
TEST(PlansdCommands, ModesOutliveACrashAndARestart) {
  const auto dir = temp_dir("commands-modes");
  Receiver rx;
  const int port = free_port();
  const std::string token = write_token(dir);
  write_file(dir / "plansd.toml", "[can]\nenabled = false\n[receiver]\ndevice = \"" + rx.slave_path +
                                      "\"\nbaud = 9600\n[api]\nlisten = \"127.0.0.1:" + std::to_string(port) +
                                      "\"\ntoken_file = \"" + (dir / "api-token").string() + "\"\n[storage]\ndatabase = \"" +
                                      (dir / "plans.db").string() + "\"\n");
  const std::vector<std::string> args{"--config", (dir / "plansd.toml").string()};
  auto modes = [&] {
    int status = 0;
    const auto j = get_json(port, "/api/v1/mode", &status);
    EXPECT_EQ(status, 200);
    return j.value_or(nlohmann::json::object());
  };
  {
    Plansd d(PLANSD, args);
    ASSERT_TRUE(d.wait_for("plansd started")) << d.log();
    EXPECT_EQ(modes()["odometer_invalid"], false);
    const auto r = post_json(port, "/api/v1/mode", {{"odometer_invalid", true}, {"gyro_mode", "directional"}}, token);
    ASSERT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(r.json()["odometer_invalid"], true);
    EXPECT_EQ(r.json()["note"].get<std::string>().find("not stored"), std::string::npos) << r.body;
    d.stop(SIGKILL);
  }
  {
    Plansd d(PLANSD, args);
    ASSERT_TRUE(d.wait_for("plansd started")) << d.log();
    EXPECT_NE(d.log().find("operator modes restored: gyro mode directional, odometer-invalid mode on"), std::string::npos)
        << d.log();
    const auto m = modes();
    EXPECT_EQ(m["odometer_invalid"], true) << m.dump();
    EXPECT_EQ(m["operator_gyro_mode"], "directional") << m.dump();
    const auto r = post_json(port, "/api/v1/mode", {{"odometer_invalid", false}, {"gyro_mode", "unit"}}, token);
    ASSERT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(d.stop(), 0) << d.log();
  }
  Plansd d(PLANSD, args);
  ASSERT_TRUE(d.wait_for("plansd started")) << d.log();
  const auto m = modes();
  EXPECT_EQ(m["odometer_invalid"], false) << m.dump();
  EXPECT_TRUE(m["operator_gyro_mode"].is_null()) << m.dump();
  EXPECT_EQ(d.stop(), 0) << d.log();
}

}  // namespace
}  // namespace plans::system_test
