// The calibration drives through the HTTP API on plansd as a process (POST /api/v1/calibration/
// magnetic and /survey), and plansctl calibrate.
//
// Commands: a live plansd with a configured start and no sensors (its filter runs at once), so
// the procedure's answers to commands (401, 400, 409, and 422 for a drive with no data) are those
// a vehicle would get.
//
// End to end: a `plans-sim record` calibration session played by `plansd --replay DIR --pace X
// --hold`, the operator's commands at the session's standing times through plansctl, the results
// compared with DIR/calibration_truth.json and found in the database. (Live CAN needs vcan, which
// this host lacks; the paced replay runs the same threads as live.)
#include <chrono>
#include <cmath>
#include <future>
#include <thread>
#include <nlohmann/json.hpp>

#include "plansd_process.hpp"

namespace plans::system_test {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr const char* kMagnetic = "/api/v1/calibration/magnetic";
constexpr const char* kSurvey = "/api/v1/calibration/survey";

std::string error_of(const Reply& r) {
  const auto j = json::parse(r.body, nullptr, false);
  return j.is_object() && j.contains("error") ? j["error"].get<std::string>() : r.body;
}

TEST(PlansdCalibrationDrives, CommandsAreAnsweredAsTheProcedureAllows) {
  const auto dir = temp_dir("calibration-drives");
  const std::string token = write_token(dir);
  const int port = free_port();
  write_file(dir / "plansd.toml", "[can]\ninterface = \"nocan9\"\n[receiver]\ndevice = \"\"\n[api]\nlisten = \"127.0.0.1:" +
                                      std::to_string(port) + "\"\ntoken_file = \"" + (dir / "api-token").string() +
                                      "\"\n[storage]\ndatabase = \"" + (dir / "plans.db").string() +
                                      "\"\n[filter]\nmagnetic_model = \"wmm2025\"\n[filter.start]\nlat_deg = 45.4\nlon_deg = -75.7\n");
  Plansd d(PLANSD, {"--config", (dir / "plansd.toml").string()});
  ASSERT_TRUE(d.wait_for("plansd started")) << d.log();
  ASSERT_TRUE(wait_json(port, "/api/v1/position", [](const json&) { return true; })) << d.log();

  EXPECT_EQ(post_json(port, kMagnetic, {{"action", "start"}}, "").status, 401);
  EXPECT_EQ(post_json(port, kMagnetic, {{"action", "start"}}, "wrong").status, 403);
  auto r = post_json(port, kMagnetic, {{"action", "go"}}, token);
  EXPECT_EQ(r.status, 400);
  EXPECT_NE(error_of(r).find("action"), std::string::npos) << r.body;
  EXPECT_EQ(post_json(port, kMagnetic, {{"action", "start"}, {"extra", 1}}, token).status, 400);

  r = post_json(port, kMagnetic, {{"action", "stop"}}, token);
  EXPECT_EQ(r.status, 409) << r.body;
  EXPECT_NE(error_of(r).find("no magnetic swing"), std::string::npos) << r.body;
  EXPECT_EQ(post_json(port, kMagnetic, {{"action", "cancel"}}, token).status, 409);

  r = post_json(port, kMagnetic, {{"action", "start"}}, token);
  ASSERT_EQ(r.status, 200) << r.body;
  auto j = json::parse(r.body);
  EXPECT_TRUE(j["collecting"].get<bool>());
  EXPECT_NEAR(j["site"]["lat_deg"].get<double>(), 45.4, 1e-6);
  EXPECT_NEAR(j["site_declination_deg"].get<double>(), -12.6, 0.3);  // WMM2025 at Ottawa
  r = post_json(port, kMagnetic, {{"action", "start"}}, token);
  EXPECT_EQ(r.status, 409);
  EXPECT_NE(error_of(r).find("already collecting"), std::string::npos) << r.body;

  // No flux valve: the stop is refused with the fit's reason and its diagnostics; nothing stored.
  r = post_json(port, kMagnetic, {{"action", "stop"}}, token);
  ASSERT_EQ(r.status, 422) << r.body;
  j = json::parse(r.body);
  EXPECT_FALSE(j["accepted"].get<bool>());
  EXPECT_FALSE(j["stored"].get<bool>());
  EXPECT_FALSE(j["applied"].get<bool>());
  EXPECT_NE(j["error"].get<std::string>().find("samples"), std::string::npos) << r.body;
  EXPECT_EQ(j["coverage"]["samples"], 0);
  EXPECT_FALSE(j.contains("coefficients_deg"));
  EXPECT_EQ(post_json(port, kMagnetic, {{"action", "stop"}}, token).status, 409);  // the stop ended it

  // Survey: the points are required; a drive without odometer readings is refused by the fit.
  r = post_json(port, kSurvey, {{"action", "start"}}, token);
  EXPECT_EQ(r.status, 400);
  EXPECT_NE(error_of(r).find("lat_deg"), std::string::npos) << r.body;
  EXPECT_EQ(post_json(port, kSurvey, {{"action", "start"}, {"lat_deg", 91}, {"lon_deg", 0}}, token).status, 400);
  EXPECT_EQ(post_json(port, kSurvey, {{"action", "stop"}, {"lat_deg", 45.4}, {"lon_deg", -75.7}}, token).status, 409);
  r = post_json(port, kSurvey, {{"action", "start"}, {"lat_deg", 45.4}, {"lon_deg", -75.7}}, token);
  ASSERT_EQ(r.status, 200) << r.body;
  r = post_json(port, kSurvey, {{"action", "stop"}, {"lat_deg", 45.4}, {"lon_deg", -75.7}}, token);
  ASSERT_EQ(r.status, 422) << r.body;
  j = json::parse(r.body);
  EXPECT_NE(j["error"].get<std::string>().find("no samples"), std::string::npos) << r.body;  // no odometer
  EXPECT_EQ(j["increments"], 0);
  EXPECT_TRUE(j["surveyed_distance_m"].is_null());  // not computed: the fit stopped before
  EXPECT_FALSE(j.contains("metres_per_pulse"));

  // plansctl, with the token file.
  const auto tf = (dir / "api-token").string();
  const auto url = "http://127.0.0.1:" + std::to_string(port);
  auto ctl = run({PLANSCTL, "calibrate", "magnetic", "start", "--url", url, "--token-file", tf});
  EXPECT_EQ(ctl.status, 0) << ctl.output;
  EXPECT_NE(ctl.output.find("magnetic swing started"), std::string::npos) << ctl.output;
  ctl = run({PLANSCTL, "calibrate", "magnetic", "start", "--url", url, "--token-file", tf});
  EXPECT_EQ(ctl.status, 1) << ctl.output;
  EXPECT_NE(ctl.output.find("already collecting"), std::string::npos) << ctl.output;
  ctl = run({PLANSCTL, "calibrate", "magnetic", "cancel", "--url", url, "--token-file", tf, "--json"});
  EXPECT_EQ(ctl.status, 0) << ctl.output;
  EXPECT_NE(ctl.output.find("\"discarded_samples\""), std::string::npos) << ctl.output;
  ctl = run({PLANSCTL, "calibrate", "survey", "stop", "--lat", "45.5", "--lon", "-75.7", "--url", url, "--token-file", tf});
  EXPECT_EQ(ctl.status, 1) << ctl.output;
  EXPECT_EQ(d.stop(), 0) << d.log();
}

// `plansd --replay DIR --pace X --hold` serves the API while the session plays at X times real
// time, and holds at its end; --db keeps what it stores.
TEST(PlansdCalibrationDrives, ARecordedCalibrationSessionIsCalibratedThroughTheApi) {
  const auto dir = temp_dir("calibration-session");
  const auto session = dir / "session";
  auto rec = run({PLANS_SIM, "record", "--scenario", "calibration-drives", "--hours", "0.2", "--out", session.string()});
  ASSERT_EQ(rec.status, 0) << rec.output;
  const auto truth = json::parse(read_text(session / "calibration_truth.json"));
  const std::string token = write_token(dir);
  const int port = free_port();
  write_file(dir / "plansd.toml", read_text(session / "session.toml") + "[api]\nlisten = \"127.0.0.1:" +
                                      std::to_string(port) + "\"\ntoken_file = \"" + (dir / "api-token").string() +
                                      "\"\n[storage]\ndatabase = \"" + (dir / "plans.db").string() + "\"\n");
  Plansd d(PLANSD, {"--replay", session.string(), "--config", (dir / "plansd.toml").string(), "--db",
                    (dir / "plans.db").string(), "--pace", "30", "--hold"});
  const double epoch = truth["session_epoch_unix_s"].get<double>();
  // Waits until the session has reached t_s (seconds since its start), by the filter's bus time.
  auto at = [&](double t_s) {
    return wait_json(port, "/api/v1/state", [&](const json& s) {
      return s.contains("bus_time_s") && s["bus_time_s"].get<double>() - epoch >= t_s;
    }, std::chrono::seconds(40));
  };
  const auto tf = (dir / "api-token").string();
  const auto url = "http://127.0.0.1:" + std::to_string(port);
  auto ctl = [&](std::vector<std::string> args) {
    std::vector<std::string> argv{PLANSCTL, "calibrate"};
    argv.insert(argv.end(), args.begin(), args.end());
    for (const char* a : {"--url", url.c_str(), "--token-file", tf.c_str(), "--json"}) argv.emplace_back(a);
    return run(argv);
  };
  // The surveyed points: where the vehicle stands (truth.csv at 60 s and 380 s).
  auto point = [&](int second) {
    std::istringstream in(read_text(session / "truth.csv"));
    std::string line;
    for (int row = -1; std::getline(in, line) && row < second; ++row) {
    }
    std::istringstream f(line);
    std::string t, lat, lon;
    std::getline(f, t, ','), std::getline(f, lat, ','), std::getline(f, lon, ',');
    return std::pair{lat, lon};
  };
  const auto [lat0, lon0] = point(60);
  const auto [lat1, lon1] = point(380);

  ASSERT_TRUE(at(20)) << d.log();
  auto r = ctl({"survey", "start", "--lat", lat0, "--lon", lon0});
  ASSERT_EQ(r.status, 0) << r.output;
  ASSERT_TRUE(at(395)) << d.log();
  r = ctl({"survey", "stop", "--lat", lat1, "--lon", lon1});
  ASSERT_EQ(r.status, 0) << r.output;
  const auto survey = json::parse(r.output);
  r = ctl({"magnetic", "start"});
  ASSERT_EQ(r.status, 0) << r.output;
  ASSERT_TRUE(at(675)) << d.log();
  // The stored calibration is an event on the live stream too.
  auto streamed = std::async(std::launch::async, [&] { return run({"curl", "-sN", "--max-time", "3", url + "/api/v1/stream"}); });
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  r = ctl({"magnetic", "stop"});
  ASSERT_EQ(r.status, 0) << r.output;
  const auto swing = json::parse(r.output);
  const std::string frames = streamed.get().output;
  EXPECT_NE(frames.find("event: event\ndata: {"), std::string::npos) << frames;
  EXPECT_NE(frames.find("\"kind\":\"calibration\""), std::string::npos) << frames;

  EXPECT_NEAR(survey["metres_per_pulse"]["new"].get<double>() / truth["odometer"]["true_metres_per_pulse"].get<double>(),
              1.0, 0.001);
  EXPECT_NEAR(survey["misalignment_deg"]["new"].get<double>(), truth["gyro_misalignment_deg"].get<double>(), 0.1);
  const auto& t = truth["deviation_deg"];
  const auto& c = swing["coefficients_deg"];
  // The curve within 0.2° at every heading (θ at the site: the declination cancels in the difference).
  double worst = 0;
  for (int h = 0; h < 360; ++h) {
    const double th = h * M_PI / 180;
    double diff = 0;
    for (const auto& [k, f] : {std::pair{"c0", 1.0}, {"a1", std::sin(th)}, {"b1", std::cos(th)},
                               {"a2", std::sin(2 * th)}, {"b2", std::cos(2 * th)}}) {
      diff += (c[k].get<double>() - t[k].get<double>()) * f;
    }
    worst = std::max(worst, std::abs(diff));
  }
  EXPECT_LT(worst, 0.2) << swing.dump();

  // Stored: the database lists them, and the events say so.
  d.stop();
  const auto list = run({PLANSCTL, "calibration", "list", "--db", (dir / "plans.db").string()});
  EXPECT_NE(list.output.find("swing"), std::string::npos) << list.output;
  EXPECT_NE(list.output.find("survey drive"), std::string::npos) << list.output;
}

}  // namespace
}  // namespace plans::system_test
