// plansd's outputs for other vehicle software, read by the real peer programs: the gpsd protocol
// server ([gpsd_out]) by gpsd's own gpspipe and by Python's gps module (Debian python3-gps), NMEA 0183
// over TCP ([nmea_out]) decoded by gpsd's gpsdecode; each compared with /api/v1/position. A paced
// replay (--pace, --hold) runs the outputs as live does; cgps in tmux shows the position. Also: a client that stops reading is
// dropped while another keeps receiving, and a client sending binary junk stops nothing.
#include <atomic>
#include <cmath>
#include <map>

#include "tests/outputs/client.hpp"
#include "tests/system/plansd_process.hpp"

namespace plans::system_test {
namespace {

using namespace std::chrono_literals;

bool have(const std::string& program) { return run({"sh", "-c", "command -v " + program}).status == 0; }

// A session of 360 s and a configuration with the API, gpsd_out and nmea_out on free ports.
struct Session {
  std::filesystem::path dir, session, config;
  int api = 0, gpsd = 0, nmea = 0;
  explicit Session(const std::string& name) : dir(temp_dir(name)), session(dir / "session"), config(dir / "plansd.toml") {
    const auto rec = run({PLANS_SIM, "record", "--scenario", "gnss-windows-gc-65n", "--hours", "0.1", "--out",
                          session.string(), "--seed", "5"});
    EXPECT_EQ(rec.status, 0) << rec.output;
    api = free_port();
    gpsd = free_port();
    nmea = free_port();
    write_file(config, read_text(session / "session.toml") + "[api]\nlisten = \"127.0.0.1:" + std::to_string(api) +
                           "\"\ntoken_file = \"\"\n[gpsd_out]\nenabled = true\nlisten = \"127.0.0.1:" +
                           std::to_string(gpsd) + "\"\n[nmea_out]\nenabled = true\nlisten = \"127.0.0.1:" +
                           std::to_string(nmea) + "\"\n");
  }
  ~Session() { std::filesystem::remove_all(dir); }
  std::vector<std::string> args(const std::vector<std::string>& more) const {
    std::vector<std::string> a{"--replay", session.string(), "--config", config.string()};
    a.insert(a.end(), more.begin(), more.end());
    return a;
  }
};

bool finished(const nlohmann::json& h) { return h.contains("replay") && h["replay"].value("finished", false); }

std::vector<nlohmann::json> json_lines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_discarded() && j.is_object()) out.push_back(j);
  }
  return out;
}

TEST(PlansdOutputs, GpspipeAndPythonGpsReadTheApisPositionFromTheGpsdServer) {
  if (!have("gpspipe") || run({"/usr/bin/python3", "-c", "import gps"}).status != 0) {
    GTEST_SKIP() << "needs gpsd-clients and python3-gps (scripts/setup)";
  }
  const Session s("outputs-gpsd");
  Plansd d(PLANSD, s.args({"--pace", "30", "--hold"}));
  ASSERT_TRUE(d.wait_for("gpsd protocol listening on")) << d.log();
  ASSERT_TRUE(wait_json(s.api, "/api/v1/position", [](const nlohmann::json&) { return true; }, 30s)) << d.log();

  // gpsd's own client, while the replay runs: VERSION, then the watch's DEVICES and WATCH, TPV, ATT.
  const auto pipe = run({"timeout", "20", "gpspipe", "-w", "-n", "10", "127.0.0.1:" + std::to_string(s.gpsd)});
  EXPECT_EQ(pipe.status, 0) << pipe.output;
  std::map<std::string, int> classes;
  for (const auto& j : json_lines(pipe.output)) ++classes[j.value("class", "")];
  EXPECT_EQ(classes["VERSION"], 1) << pipe.output;
  EXPECT_GE(classes["TPV"], 2) << pipe.output;
  EXPECT_GE(classes["ATT"], 2) << pipe.output;
  for (const auto& j : json_lines(pipe.output)) {
    if (j.value("class", "") != "TPV" || !j.contains("lat")) continue;
    EXPECT_TRUE(j["status"] == 5 || j["status"] == 6) << j;
    EXPECT_EQ(j["mode"], 3) << j;
    EXPECT_TRUE(j.contains("eph") && j.contains("time") && j.contains("track") && j.contains("speed")) << j;
  }

  // The held final state: the TPV Python's gps module reads is /api/v1/position.
  // /health counts the client.
  ASSERT_TRUE(wait_json(s.api, "/api/v1/health", [](const nlohmann::json& h) {
    return h["links"]["gpsd_out"]["connections"].get<int>() >= 1 && h["links"]["gpsd_out"]["messages_sent"].get<int>() >= 10;
  }, 10s)) << d.log();
  // The held final state.
  ASSERT_TRUE(wait_json(s.api, "/api/v1/health", finished, 60s)) << d.log();
  const auto position = get_json(s.api, "/api/v1/position");
  ASSERT_TRUE(position) << d.log();
  const auto script = s.dir / "read_tpv.py";
  write_file(script, R"(import json, sys
import gps
session = gps.gps(host="127.0.0.1", port=int(sys.argv[1]), mode=gps.WATCH_ENABLE | gps.WATCH_JSON)
for _ in range(50):
    report = session.next()
    if report["class"] == "TPV" and report.get("lat") is not None:
        print(json.dumps({"lat": report["lat"], "lon": report["lon"], "mode": report["mode"],
                          "status": report.get("status"), "time": report.get("time"),
                          "fix_lat": session.fix.latitude, "fix_mode": session.fix.mode}))
        break
)");
  const auto py = run({"timeout", "20", "/usr/bin/python3", script.string(), std::to_string(s.gpsd)});
  ASSERT_EQ(py.status, 0) << py.output;
  const auto tpv = nlohmann::json::parse(py.output);
  EXPECT_DOUBLE_EQ(tpv["lat"].get<double>(), (*position)["lat_deg"].get<double>()) << py.output;
  EXPECT_DOUBLE_EQ(tpv["lon"].get<double>(), (*position)["lon_deg"].get<double>()) << py.output;
  EXPECT_DOUBLE_EQ(tpv["fix_lat"].get<double>(), (*position)["lat_deg"].get<double>());
  EXPECT_EQ(tpv["fix_mode"], 3);
  EXPECT_EQ(tpv["time"], (*position)["time"]);
  EXPECT_EQ(get_json(s.api, "/api/v1/position"), position) << "the held state stood still";

  const auto health = get_json(s.api, "/api/v1/health");
  ASSERT_TRUE(health);
  const auto& link = (*health)["links"]["gpsd_out"];
  EXPECT_EQ(link["state"], "listening");
  EXPECT_EQ(link["port"], s.gpsd);
  EXPECT_EQ(link["drops"], 0);
  const auto metrics = run({"curl", "-s", "http://127.0.0.1:" + std::to_string(s.api) + "/metrics"});
  EXPECT_NE(metrics.output.find("plans_output_clients{output=\"gpsd_out\"}"), std::string::npos) << metrics.output;
  EXPECT_NE(metrics.output.find("plans_output_messages_total{output=\"nmea_out\"}"), std::string::npos);
  EXPECT_EQ(d.stop(), 0) << d.log();
}

// "2026-07-02T00:06:00.250Z" → seconds of the day (the sessions stay inside one day).
double second_of_day(const std::string& iso) {
  return std::stoi(iso.substr(11, 2)) * 3600.0 + std::stoi(iso.substr(14, 2)) * 60.0 + std::stod(iso.substr(17, 6));
}

TEST(PlansdOutputs, GpsdecodeDecodesTheNmeaOutputAsTheApisPosition) {
  if (!have("gpsdecode")) GTEST_SKIP() << "needs gpsd-clients (scripts/setup)";
  const Session s("outputs-nmea");
  // Slowly, so that the API can be read at every solution the output sends.
  Plansd d(PLANSD, s.args({"--pace", "2", "--hold"}));
  ASSERT_TRUE(d.wait_for("NMEA 0183 out listening on")) << d.log();
  ASSERT_TRUE(wait_json(s.api, "/api/v1/position", [](const nlohmann::json&) { return true; }, 30s)) << d.log();
  // /api/v1/position by its time, read every 20 ms while the sentences are captured.
  std::map<std::string, nlohmann::json> positions;
  std::atomic<bool> capturing{true};
  std::thread poller([&] {
    while (capturing) {
      if (const auto p = get_json(s.api, "/api/v1/position"); p && (*p)["time"].is_string()) {
        positions[(*p)["time"].get<std::string>()] = *p;
      }
      std::this_thread::sleep_for(20ms);
    }
  });
  outputs::test::Client c(static_cast<std::uint16_t>(s.nmea));
  std::string captured;
  for (int i = 0; i < 6 * 8; ++i) {
    const auto line = c.line(3s);
    if (!line) break;
    captured += *line;
  }
  capturing = false;
  poller.join();
  for (const char* type : {"$INGGA,", "$INRMC,", "$INHDT,", "$INVTG,", "$INGST,", "$INZDA,"}) {
    EXPECT_NE(captured.find(type), std::string::npos) << type << " in\n" << captured;
  }
  const auto file = s.dir / "captured.nmea";
  write_file(file, captured);
  const auto decoded = run({"sh", "-c", "gpsdecode < '" + file.string() + "'"});
  ASSERT_EQ(decoded.status, 0) << decoded.output;
  // gpsdecode reports an epoch's TPV when the next one begins: up to 7 of the 8.
  int compared = 0;
  for (const auto& tpv : json_lines(decoded.output)) {
    if (tpv.value("class", "") != "TPV" || !tpv.contains("lat") || !tpv.contains("time")) continue;
    const double t = second_of_day(tpv["time"].get<std::string>());
    for (const auto& [time, p] : positions) {
      if (std::abs(second_of_day(time) - t) > 0.006) continue;  // the sentences carry centiseconds
      ++compared;
      // ddmm.mmmmm: 1e-5 minute is 2 cm; gpsdecode prints 9 decimals of a degree.
      EXPECT_NEAR(tpv["lat"].get<double>(), p["lat_deg"].get<double>(), 2e-7) << tpv << "\n" << p;
      EXPECT_NEAR(tpv["lon"].get<double>(), p["lon_deg"].get<double>(), 2e-7) << tpv << "\n" << p;
      EXPECT_NEAR(tpv["altMSL"].get<double>(), p["height_m"].get<double>(), 0.006) << tpv;
      EXPECT_NEAR(tpv["speed"].get<double>(), p["speed_mps"].get<double>(), 0.001) << tpv;
      break;
    }
  }
  EXPECT_GE(compared, 3) << positions.size() << " positions read; decoded:\n" << decoded.output;
  const auto health = get_json(s.api, "/api/v1/health");
  ASSERT_TRUE(health);
  EXPECT_EQ((*health)["links"]["nmea_out"]["state"], "listening");
  EXPECT_GE((*health)["links"]["nmea_out"]["messages_sent"].get<int>(), 6);  // counted (the snapshot lags a second)
  EXPECT_EQ(d.stop(), 0) << d.log();
}

TEST(PlansdOutputs, AClientThatStopsReadingIsDroppedAndJunkStopsNothing) {
  const Session s("outputs-slow");
  Plansd d(PLANSD, s.args({"--pace", "20", "--hold"}));
  ASSERT_TRUE(d.wait_for("gpsd protocol listening on")) << d.log();
  const auto port = static_cast<std::uint16_t>(s.gpsd);
  outputs::test::Client reader(port);
  ASSERT_TRUE(reader.line());  // VERSION
  ASSERT_TRUE(reader.send("?WATCH={\"enable\":true,\"json\":true};"));
  // Asks for everything and never reads a byte of it.
  outputs::test::Client stalled(port, 4096);
  std::string polls = "?WATCH={\"enable\":true,\"json\":true};";
  for (int i = 0; i < 1500; ++i) polls += "?POLL;";
  ASSERT_TRUE(stalled.send(polls + "\n"));
  // Sends binary junk, then a request.
  outputs::test::Client junk(port);
  std::string bytes;
  for (int i = 0; i < 300000; ++i) bytes += static_cast<char>((i * 131) % 251);
  ASSERT_TRUE(junk.send(bytes));

  const auto dropped = wait_json(s.api, "/api/v1/health", [](const nlohmann::json& h) {
    return h["links"]["gpsd_out"]["drops"].get<int>() >= 1;
  }, 20s);
  ASSERT_TRUE(dropped) << d.log();
  EXPECT_TRUE(stalled.closed_by_server(3s));
  // The reader kept receiving all along and still does.
  int tpvs = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < 2s) {
    const auto line = reader.line(2s);
    ASSERT_TRUE(line) << "the reader was cut off";
    if (line->find("\"class\":\"TPV\"") != std::string::npos) ++tpvs;
  }
  EXPECT_GE(tpvs, 2);
  // The junk sender is still connected and is answered once it asks properly; newcomers are greeted.
  ASSERT_TRUE(junk.send("\n?VERSION;\n"));
  bool answered = false;
  for (int i = 0; i < 20 && !answered; ++i) {
    const auto line = junk.line(2s);
    if (!line) break;
    answered = line->find("\"class\":\"VERSION\"") != std::string::npos;
  }
  EXPECT_TRUE(answered);
  outputs::test::Client late(port);
  const auto hello = late.line();
  ASSERT_TRUE(hello);
  EXPECT_NE(hello->find("\"class\":\"VERSION\""), std::string::npos);
  const auto health = get_json(s.api, "/api/v1/health");
  EXPECT_EQ((*health)["links"]["gpsd_out"]["drops"], 1);
  EXPECT_EQ(d.stop(), 0) << d.log();
}

// cgps (Debian gpsd-tools), the curses client, in a detached tmux of its own (a private socket):
// its screen shows the held position of /api/v1/position and a dead-reckoning status.
TEST(PlansdOutputs, CgpsInTmuxShowsTheApisPosition) {
  if (!have("cgps") || !have("tmux")) GTEST_SKIP() << "needs gpsd-tools (cgps) and tmux (scripts/setup)";
  const Session s("outputs-cgps");
  Plansd d(PLANSD, s.args({"--pace", "90", "--hold"}));
  ASSERT_TRUE(wait_json(s.api, "/api/v1/health", finished, 60s)) << d.log();
  const auto position = get_json(s.api, "/api/v1/position");
  ASSERT_TRUE(position) << d.log();
  const std::string socket = "plans-cgps-" + std::to_string(::getpid());
  const auto started = run({"tmux", "-L", socket, "new-session", "-d", "-s", "cgps", "-x", "100", "-y", "30",
                            "cgps 127.0.0.1:" + std::to_string(s.gpsd) + "; sleep 30"});
  ASSERT_EQ(started.status, 0) << started.output;
  const double lat = (*position)["lat_deg"].get<double>(), lon = (*position)["lon_deg"].get<double>();
  char want_lat[64], want_lon[64];
  std::snprintf(want_lat, sizeof want_lat, "%.8f %c", std::abs(lat), lat < 0 ? 'S' : 'N');
  std::snprintf(want_lon, sizeof want_lon, "%.8f %c", std::abs(lon), lon < 0 ? 'W' : 'E');
  std::string screen;
  for (int i = 0; i < 50; ++i) {
    std::this_thread::sleep_for(200ms);
    screen = run({"tmux", "-L", socket, "capture-pane", "-p", "-t", "cgps"}).output;
    if (screen.find(want_lat) != std::string::npos && screen.find("FIX") != std::string::npos) break;
  }
  run({"tmux", "-L", socket, "kill-server"});
  EXPECT_NE(screen.find(want_lat), std::string::npos) << want_lat << " not on\n" << screen;
  EXPECT_NE(screen.find(want_lon), std::string::npos) << want_lon << " not on\n" << screen;
  EXPECT_TRUE(screen.find("3D GNSSDR FIX") != std::string::npos || screen.find("3D DR FIX") != std::string::npos)
      << screen;
  EXPECT_EQ(d.stop(), 0) << d.log();
}

}  // namespace
}  // namespace plans::system_test
