// The track exports as users open them: a simulated drive stored by plansd --replay, served by
// plansd live from the database; GET /api/v1/track.gpx opens in GDAL (ogrinfo: the track layer and
// every point) and gpsbabel (the points' lat/lon are /track's), the GeoJSON in GDAL; plansctl export
// writes the same files.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "tests/system/plansd_process.hpp"

namespace plans::system_test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// "Feature Count: N" of `layer` in ogrinfo's summary (-so) of `file`; -1 when it is not there.
long feature_count(const fs::path& file, const std::string& layer, std::string* output = nullptr) {
  const Result r = run({"ogrinfo", "-ro", "-so", "-al", file.string()});
  if (output) *output = r.output;
  if (r.status != 0) return -1;
  const auto at = r.output.find("Layer name: " + layer + "\n");
  if (at == std::string::npos) return -1;
  const auto count = r.output.find("Feature Count: ", at);
  if (count == std::string::npos) return -1;
  return std::stol(r.output.substr(count + 15));
}

class PlansdExports : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(temp_dir("exports"));
    const fs::path db = *dir_ / "plans.db";
    const auto session = *dir_ / "session";
    const auto rec = run({PLANS_SIM, "record", "--scenario", "gnss-windows-gc-65n", "--hours", "0.1", "--out",
                          session.string(), "--seed", "11"});
    ASSERT_EQ(rec.status, 0) << rec.output;
    const auto replay = run({PLANSD, "--replay", session.string(), "--db", db.string()});
    ASSERT_EQ(replay.status, 0) << replay.output;
    port_ = free_port();
    write_token(*dir_);
    write_file(*dir_ / "live.toml", "[can]\nenabled = false\n[receiver]\ndevice = \"\"\n[api]\nlisten = \"127.0.0.1:" +
                                        std::to_string(port_) + "\"\ntoken_file = \"" + (*dir_ / "api-token").string() +
                                        "\"\n[storage]\ndatabase = \"" + db.string() + "\"\n");
    plansd_ = new Plansd(PLANSD, {"--config", (*dir_ / "live.toml").string()});
    ASSERT_TRUE(plansd_->wait_for("plansd started")) << plansd_->log();
  }
  static void TearDownTestSuite() {
    if (plansd_) {
      EXPECT_EQ(plansd_->stop(), 0) << plansd_->log();
    }
    delete plansd_;
    if (dir_) fs::remove_all(*dir_);
    delete dir_;
  }
  void SetUp() override { ASSERT_TRUE(plansd_) << "the suite's set-up failed"; }
  // /track's points (one page: a 6-minute drive is under 10000).
  static json track(const std::string& query = "") {
    const Reply r = request(port_, "GET", "/api/v1/track?limit=10000" + query);
    EXPECT_EQ(r.status, 200) << r.body;
    return r.json()["points"];
  }
  static fs::path save(const std::string& name, const Reply& r) {
    write_file(*dir_ / name, r.body);
    return *dir_ / name;
  }

  static inline fs::path* dir_ = nullptr;
  static inline Plansd* plansd_ = nullptr;
  static inline int port_ = 0;
};

TEST_F(PlansdExports, GpxOpensInGdalWithEveryPoint) {
  const json points = track();
  ASSERT_GT(points.size(), 300u);
  const Reply gpx = request(port_, "GET", "/api/v1/track.gpx");
  ASSERT_EQ(gpx.status, 200) << gpx.body;
  EXPECT_EQ(gpx.content_type, "application/gpx+xml");
  const fs::path file = save("track.gpx", gpx);
  std::string info;
  EXPECT_EQ(feature_count(file, "tracks", &info), 1) << info;
  EXPECT_EQ(feature_count(file, "track_points"), static_cast<long>(points.size())) << info;
  EXPECT_EQ(feature_count(file, "waypoints"), 0) << info;
}

TEST_F(PlansdExports, GpxPointsInGpsbabelAreTracksLatLon) {
  json points = track();
  ASSERT_GT(points.size(), 100u);
  // A window inside the drive: since/until bound the export as they bound /track.
  const std::string from = points[20]["time"], to = points[80]["time"];
  points = track("&since=" + from + "&until=" + to);
  ASSERT_EQ(points.size(), 61u);
  const Reply gpx = request(port_, "GET", "/api/v1/track.gpx?since=" + from + "&until=" + to);
  ASSERT_EQ(gpx.status, 200) << gpx.body;
  const fs::path file = save("window.gpx", gpx);
  // -t: the tracks (gpsbabel's default is the waypoints alone).
  const Result csv = run({"gpsbabel", "-t", "-i", "gpx", "-f", file.string(), "-o", "unicsv", "-F", "-"});
  ASSERT_EQ(csv.status, 0) << csv.output;
  std::istringstream in(csv.output);
  std::string header;
  std::getline(in, header);
  if (!header.empty() && header.back() == '\r') header.pop_back();  // unicsv ends its lines with CR LF
  ASSERT_EQ(header, "No,Latitude,Longitude,Altitude,Date,Time") << csv.output;
  std::size_t i = 0;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string x; std::getline(s, x, ',');) f.push_back(x);
    ASSERT_EQ(f.size(), 6u) << line;
    ASSERT_LT(i, points.size()) << line;
    // unicsv prints 6 decimals of a degree and 1 of a metre (the file has 7 and 3): within half a
    // unit of its last digit, and the file's own rounding.
    EXPECT_NEAR(std::stod(f[1]), points[i]["lat_deg"].get<double>(), 0.5e-6 + 0.5e-7) << line;
    EXPECT_NEAR(std::stod(f[2]), points[i]["lon_deg"].get<double>(), 0.5e-6 + 0.5e-7) << line;
    EXPECT_NEAR(std::stod(f[3]), points[i]["height_m"].get<double>(), 0.05 + 0.0005) << line;
    // 2026/07/02,10:11:12.345 is /track's 2026-07-02T10:11:12.345Z (whole seconds without ".000").
    std::string t = f[4] + "T" + f[5] + (f[5].find('.') == std::string::npos ? ".000Z" : "Z");
    std::replace(t.begin(), t.end(), '/', '-');
    EXPECT_EQ(t, points[i]["time"]) << line;
    ++i;
  }
  EXPECT_EQ(i, points.size()) << csv.output;
}

TEST_F(PlansdExports, GeojsonOpensInGdalALineAndEveryPoint) {
  const json points = track();
  const Reply geo = request(port_, "GET", "/api/v1/track.geojson");
  ASSERT_EQ(geo.status, 200) << geo.body;
  EXPECT_EQ(geo.content_type, "application/geo+json");
  const fs::path file = save("track.geojson", geo);
  std::string info;
  EXPECT_EQ(feature_count(file, "track", &info), static_cast<long>(points.size()) + 1) << info;
  const json doc = geo.json();
  EXPECT_EQ(doc["features"][0]["geometry"]["type"], "LineString");
  EXPECT_EQ(doc["features"][0]["geometry"]["coordinates"].size(), points.size());
  const json& last = doc["features"][points.size()];
  EXPECT_EQ(last["properties"]["time"], points.back()["time"]);
  EXPECT_NEAR(last["geometry"]["coordinates"][0].get<double>(), points.back()["lon_deg"].get<double>(), 0.51e-7);
}

TEST_F(PlansdExports, BadParametersAre400AndSmoothedIsEmptyUntilSmoothed) {
  Reply r = request(port_, "GET", "/api/v1/track.gpx?limit=10");
  EXPECT_EQ(r.status, 400);
  EXPECT_NE(r.body.find("unknown parameter 'limit'"), std::string::npos) << r.body;
  r = request(port_, "GET", "/api/v1/track.geojson?since=noon");
  EXPECT_EQ(r.status, 400);
  EXPECT_NE(r.body.find("since: 'noon'"), std::string::npos) << r.body;
  r = request(port_, "GET", "/api/v1/track.geojson?smoothed=true");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["features"].size(), 0u);
  EXPECT_EQ(request(port_, "POST", "/api/v1/track.gpx", "").status, 405);
}

TEST_F(PlansdExports, PlansctlExportWritesTheApisFiles) {
  const std::string url = "http://127.0.0.1:" + std::to_string(port_);
  const fs::path out = *dir_ / "ctl.gpx";
  const Result r = run({PLANSCTL, "export", "gpx", "--url", url, "--out", out.string()});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(read_text(out), request(port_, "GET", "/api/v1/track.gpx").body);
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  const Result geo = run({PLANSCTL, "export", "geojson", "--url", url, "--since", "2030-01-01"});
  ASSERT_EQ(geo.status, 0) << geo.output;
  EXPECT_EQ(json::parse(geo.output)["features"].size(), 0u) << geo.output;
  const Result bad = run({PLANSCTL, "export", "kml", "--url", url});
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("expected geojson or gpx"), std::string::npos) << bad.output;
  const Result refused = run({PLANSCTL, "export", "gpx", "--url", url, "--until", "soon"});
  EXPECT_EQ(refused.status, 1) << refused.output;
  EXPECT_NE(refused.output.find("until: 'soon'"), std::string::npos) << refused.output;
}

}  // namespace
}  // namespace plans::system_test
