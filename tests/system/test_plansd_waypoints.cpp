// plansd as a process with a token file and a receiver on a pty: waypoints by API and by plansctl,
// a route, /steer and its advance on arrival (an event, stored and streamed), everything kept over a
// restart, GPX out (read by ogrinfo and gpsbabel) and back in, bad inputs named, 401/403, and
// SIGKILL in the middle of waypoint writes.
// GCC 12 warns falsely inside std::regex's std::function under -fsanitize (-Wmaybe-uninitialized in
// bits/std_function.h, GCC bug 105562), which -Werror would make an error in the sanitizer build.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <cmath>
#include <cstring>
#include <regex>

#include "bridges/nmea/encoder.hpp"
#include "filter/gridref.hpp"
#include "tests/system/plansd_process.hpp"
#include "tests/system/pty.hpp"

namespace plans::system_test {
namespace {

using nlohmann::json;

// One receiver cycle at (lat, lon), moving at speed_mps along track_deg.
std::string cycle(double tod, double lat, double lon, double speed_mps, double track_deg) {
  nmea::Zda z;
  z.time_of_day_s = tod, z.date = nmea::Date{2026, 12, 14};
  nmea::Gga g;
  g.time_of_day_s = tod, g.lat_deg = lat, g.lon_deg = lon, g.fix_quality = 1, g.satellites = 9, g.hdop = 0.8;
  g.alt_msl_m = 70.0, g.geoid_sep_m = 0.0;
  nmea::Rmc r;
  r.time_of_day_s = tod, r.valid = true, r.lat_deg = lat, r.lon_deg = lon, r.speed_mps = speed_mps,
  r.track_deg = track_deg;
  r.date = nmea::Date{2026, 12, 14};
  return nmea::encode(z) + "\r\n" + nmea::encode(g) + "\r\n" + nmea::encode(r) + "\r\n";
}

struct Daemon {
  std::filesystem::path dir;
  int port = 0;
  std::string token;
  std::unique_ptr<Pty> pty = std::make_unique<Pty>();
  std::unique_ptr<Plansd> plansd;
  double tod = 12 * 3600.0;

  explicit Daemon(const std::string& name) : dir(temp_dir(name)), port(free_port()), token(write_token(dir)) {
    std::filesystem::create_symlink(pty->slave_path, dir / "gps");
    write_file(dir / "plansd.toml", "[can]\nenabled = false\n[receiver]\ndevice = \"" + (dir / "gps").string() +
                                        "\"\nbaud = 9600\n[api]\nlisten = \"127.0.0.1:" + std::to_string(port) +
                                        "\"\ntoken_file = \"" + (dir / "api-token").string() +
                                        "\"\n[storage]\ndatabase = \"" + (dir / "plans.db").string() + "\"\n");
  }
  void start() {
    plansd = std::make_unique<Plansd>(PLANSD, std::vector<std::string>{"--config", (dir / "plansd.toml").string()});
    ASSERT_TRUE(plansd->wait_for("plansd started")) << plansd->log();
  }
  // The receiver at (lat, lon) for a few cycles. The vehicle does not drive: without the CAN
  // sensors the filter holds its position and its gate refuses a receiver that runs away, so
  // arrival is tested by moving the waypoint to the vehicle (its geometry: tests/filter/test_steer).
  void at(double lat, double lon) {
    for (int i = 0; i < 8; ++i, tod += 0.25) {
      pty->write(cycle(tod, lat, lon, 0.0, 90.0));
      pty->read_available();  // the aiding plansd writes back: not needed here
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
  }
  Reply get(const std::string& path) const { return request(port, "GET", path); }
  Reply post(const std::string& path, const json& body) const { return post_json(port, path, body, token); }
  Result ctl(std::vector<std::string> args) const {
    args.insert(args.begin(), PLANSCTL);
    args.insert(args.end(), {"--url", "http://127.0.0.1:" + std::to_string(port), "--token-file", (dir / "api-token").string()});
    return run(args);
  }
};

TEST(PlansdWaypoints, RouteSteerArrivalRestartAndGpx) {
  Daemon d("waypoints");
  d.start();
  // Before any position: /steer has nothing to say yet.
  EXPECT_EQ(d.get("/api/v1/steer").status, 503);

  // Writes need the token: none is 401, a wrong one 403, and nothing is stored.
  const json body{{"name", "start"}, {"lat_deg", 60.0}, {"lon_deg", 25.0}};
  EXPECT_EQ(request(d.port, "POST", "/api/v1/waypoints", "", body.dump()).status, 401);
  EXPECT_EQ(request(d.port, "POST", "/api/v1/waypoints", "wrong", body.dump()).status, 403);
  EXPECT_EQ(d.get("/api/v1/waypoints").json()["count"], 0);

  // Three waypoints eastwards along 60°N, each in another form.
  Reply r = d.post("/api/v1/waypoints", body);
  ASSERT_EQ(r.status, 201) << r.body;
  const int a = r.json()["id"];
  EXPECT_TRUE(r.json().contains("utm") && r.json().contains("mgrs"));
  const auto b_grid = gridref::to_grid(60.0, 25.001);
  r = d.post("/api/v1/waypoints", {{"name", "middle"},
                                  {"utm", {{"zone", b_grid.zone}, {"hemisphere", "N"}, {"easting_m", b_grid.easting_m},
                                           {"northing_m", b_grid.northing_m}}}});
  ASSERT_EQ(r.status, 201) << r.body;
  const int b = r.json()["id"];
  EXPECT_NEAR(r.json()["lon_deg"].get<double>(), 25.001, 1e-9);
  // By plansctl, with an MGRS reference.
  Result c_out = d.ctl({"waypoint", "add", "end", "--mgrs", gridref::to_grid(60.0, 25.002, 5).mgrs, "--json"});
  ASSERT_EQ(c_out.status, 0) << c_out.output;
  const int c = json::parse(c_out.output)["id"];
  Result listed = d.ctl({"waypoint", "list"});
  EXPECT_EQ(listed.status, 0);
  EXPECT_NE(listed.output.find("middle"), std::string::npos) << listed.output;

  // Bad inputs are named.
  r = d.post("/api/v1/waypoints", {{"name", "x"}, {"lat_deg", 95}, {"lon_deg", 1}});
  EXPECT_EQ(r.status, 400);
  EXPECT_NE(r.body.find("lat_deg"), std::string::npos) << r.body;
  r = d.post("/api/v1/waypoints", {{"name", "x"}, {"lat_deg", 1}, {"lon_deg", 1}, {"mgrs", "35VLG"}});
  EXPECT_EQ(r.status, 400);
  EXPECT_NE(r.body.find("exactly one"), std::string::npos) << r.body;
  r = put_json(d.port, "/api/v1/route", {{"waypoints", {a, 999}}}, d.token);
  EXPECT_EQ(r.status, 400);
  EXPECT_NE(r.body.find("waypoints[1]: no waypoint 999"), std::string::npos) << r.body;
  EXPECT_EQ(d.get("/api/v1/waypoints/999").status, 404);

  // The route, set by plansctl; its waypoints cannot be deleted.
  Result set = d.ctl({"route", "set", std::to_string(a), std::to_string(b), std::to_string(c), "--radius", "10"});
  ASSERT_EQ(set.status, 0) << set.output;
  auto route = d.get("/api/v1/route").json();
  EXPECT_EQ(route["waypoints"], json({a, b, c}));
  EXPECT_EQ(route["active_leg"], 0);
  r = request(d.port, "DELETE", "/api/v1/waypoints/" + std::to_string(b), d.token);
  EXPECT_EQ(r.status, 409);
  EXPECT_NE(r.body.find("in the route"), std::string::npos) << r.body;

  // On the first leg, 8 m south of it: right of an eastbound track. The leg along 60°N is 56 m long,
  // so the geodesic and the parallel part by well under a millimetre: the cross-track distance is
  // the meridian arc from the filter's latitude to 60° (111 412 m per degree there).
  d.at(60.0 - 8.0 / 111412.0, 25.0002);
  auto steer = wait_json(d.port, "/api/v1/steer", [](const json& j) { return j.contains("cross_track_m"); });
  ASSERT_TRUE(steer) << d.plansd->log();
  steer = get_json(d.port, "/api/v1/steer");
  const auto position = get_json(d.port, "/api/v1/position");
  ASSERT_TRUE(steer && position);
  EXPECT_EQ((*steer)["leg"]["from"]["id"], a);
  EXPECT_EQ((*steer)["leg"]["to"]["id"], b);
  EXPECT_NEAR((*steer)["cross_track_m"].get<double>(), (60.0 - (*position)["lat_deg"].get<double>()) * 111412.0, 0.05)
      << steer->dump() << position->dump();
  EXPECT_GT((*steer)["cross_track_m"].get<double>(), 4.0);
  EXPECT_GT((*steer)["distance_m"].get<double>(), 30.0);
  EXPECT_NEAR((*steer)["bearing_deg"].get<double>(), 80.0, 10.0);
  for (const char* key : {"desired_heading_deg", "course_deviation_deg", "eta_s", "bow_tie"}) {
    EXPECT_TRUE(steer->contains(key)) << key;
  }
  Result ctl_steer = d.ctl({"steer"});
  EXPECT_EQ(ctl_steer.status, 0) << ctl_steer.output;
  EXPECT_NE(ctl_steer.output.find("middle"), std::string::npos) << ctl_steer.output;

  // The middle waypoint moved to 5 m east of the vehicle, inside the radius: the route moves on by
  // itself (the 1 Hz loop), and the arrival is an event in the table.
  const double here_lat = (*position)["lat_deg"], here_lon = (*position)["lon_deg"];
  const double metre_lon = 1.0 / (111320.0 * std::cos(here_lat * M_PI / 180));
  r = put_json(d.port, "/api/v1/waypoints/" + std::to_string(b),
               {{"name", "middle"}, {"lat_deg", here_lat}, {"lon_deg", here_lon + 5 * metre_lon}}, d.token);
  ASSERT_EQ(r.status, 200) << r.body;
  auto moved = wait_json(d.port, "/api/v1/route", [](const json& j) { return j["active_leg"] == 1; }, std::chrono::seconds(10));
  ASSERT_TRUE(moved) << d.plansd->log() << d.get("/api/v1/position").body << d.get("/api/v1/steer").body;
  auto events = wait_json(d.port, "/api/v1/events", [](const json& j) {
    for (const auto& e : j["events"]) {
      if (e["kind"] == "waypoint_arrival") return true;
    }
    return false;
  });
  ASSERT_TRUE(events) << d.get("/api/v1/events").body;
  steer = get_json(d.port, "/api/v1/steer");
  ASSERT_TRUE(steer);
  EXPECT_EQ((*steer)["leg"]["to"]["id"], c);

  // GPX out, read by two independent readers.
  r = d.get("/api/v1/waypoints.gpx");
  ASSERT_EQ(r.status, 200);
  EXPECT_NE(r.content_type.find("application/gpx+xml"), std::string::npos);
  write_file(d.dir / "out.gpx", r.body);
  Result ogr = run({"ogrinfo", "-ro", "-al", (d.dir / "out.gpx").string(), "waypoints"});
  EXPECT_EQ(ogr.status, 0) << ogr.output;
  EXPECT_NE(ogr.output.find("Feature Count: 3"), std::string::npos) << ogr.output;
  EXPECT_NE(ogr.output.find("name (String) = middle"), std::string::npos) << ogr.output;
  Result babel = run({"gpsbabel", "-i", "gpx", "-f", (d.dir / "out.gpx").string(), "-o", "unicsv", "-F", "-"});
  EXPECT_EQ(babel.status, 0) << babel.output;
  for (const char* name : {"start", "middle", "end"}) EXPECT_NE(babel.output.find(name), std::string::npos) << babel.output;

  // GPX back in: the same names, new ids; a malformed file imports nothing.
  r = request(d.port, "POST", "/api/v1/waypoints.gpx", d.token, read_text(d.dir / "out.gpx"), "application/gpx+xml");
  ASSERT_EQ(r.status, 201) << r.body;
  EXPECT_EQ(r.json()["count"], 3);
  EXPECT_EQ(r.json()["waypoints"][1]["name"], "middle");
  r = request(d.port, "POST", "/api/v1/waypoints.gpx", d.token,
              "<?xml version=\"1.0\"?>\n<gpx>\n<wpt lat=\"1\" lon=\"2\"><name>a</name></wpt>\n<wpt lat=\"1\">\n</gpx>\n",
              "text/xml");
  EXPECT_EQ(r.status, 400);
  EXPECT_NE(r.body.find("line"), std::string::npos) << r.body;
  EXPECT_EQ(request(d.port, "POST", "/api/v1/waypoints.gpx", d.token, "<gpx/>", "application/json").status, 415);
  EXPECT_EQ(d.get("/api/v1/waypoints").json()["count"], 6);

  // Kept over a restart: the waypoints, the route and its progress.
  EXPECT_EQ(d.plansd->stop(SIGTERM), 0) << d.plansd->log();
  d.start();
  EXPECT_EQ(d.get("/api/v1/waypoints").json()["count"], 6);
  route = d.get("/api/v1/route").json();
  EXPECT_EQ(route["waypoints"], json({a, b, c}));
  EXPECT_EQ(route["active_leg"], 1);
  EXPECT_EQ(route["arrival_radius_m"], 10.0);

  // The end waypoint 5 m from the vehicle: the route is done and /steer says so.
  d.at(60.0 - 8.0 / 111412.0, 25.0002);
  r = put_json(d.port, "/api/v1/waypoints/" + std::to_string(c),
               {{"name", "end"}, {"lat_deg", here_lat}, {"lon_deg", here_lon - 5 * metre_lon}}, d.token);
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_TRUE(wait_json(d.port, "/api/v1/route", [](const json& j) { return j["done"] == true; }, std::chrono::seconds(10)))
      << d.plansd->log();
  EXPECT_TRUE(get_json(d.port, "/api/v1/steer").value_or(json())["leg"].is_null());
  // Off the route now, a waypoint can go; plansctl rm.
  EXPECT_EQ(put_json(d.port, "/api/v1/route", {{"waypoints", json::array()}}, d.token).status, 200);
  Result rm = d.ctl({"waypoint", "rm", std::to_string(b)});
  EXPECT_EQ(rm.status, 0) << rm.output;
  EXPECT_EQ(d.get("/api/v1/waypoints/" + std::to_string(b)).status, 404);
}

// SIGKILL while waypoints are being written: the file passes integrity_check, and every write the
// API answered is there (each one transaction; the one in flight is either there or not).
TEST(PlansdWaypoints, SigkillDuringWritesLeavesTheTableIntact) {
  Daemon d("waypoints-kill");
  d.start();
  std::atomic<int> answered{0};
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    for (int i = 0; !stop; ++i) {
      std::string gpx = "<gpx>";
      for (int k = 0; k < 50; ++k) gpx += "<wpt lat=\"1\" lon=\"" + std::to_string(k * 0.01) + "\"><name>batch</name></wpt>";
      gpx += "</gpx>";
      if (request(d.port, "POST", "/api/v1/waypoints.gpx", d.token, gpx, "application/gpx+xml").status == 201) ++answered;
      else break;
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  d.plansd->stop(SIGKILL);
  stop = true;
  writer.join();
  ASSERT_GT(answered.load(), 2);
  Result check = run({"sqlite3", (d.dir / "plans.db").string(), "PRAGMA integrity_check; SELECT count(*) FROM waypoints;"});
  ASSERT_EQ(check.status, 0) << check.output;
  std::istringstream lines(check.output);
  std::string ok;
  long count = 0;
  lines >> ok >> count;
  EXPECT_EQ(ok, "ok") << check.output;
  // Whole imports only: 50 per answered one, and at most the one in flight beyond them.
  EXPECT_EQ(count % 50, 0) << count;
  EXPECT_GE(count, answered.load() * 50L);
  EXPECT_LE(count, (answered.load() + 1) * 50L);
}

}  // namespace
}  // namespace plans::system_test
