// plans-sim record → plansd --replay --db → plansctl smooth --db --csv: the fixed-interval smoother
// over a stored drive, against the drive's truth, and the smoothed track served by plansd live
// (/api/v1/track?smoothed=true).
#include <cmath>
#include <map>
#include <sstream>

#include "tests/system/plansd_process.hpp"

namespace plans::system_test {
namespace {

namespace fs = std::filesystem;

struct Point {
  double lat, lon;
};
std::map<std::string, Point> read_points(const fs::path& p) {
  std::map<std::string, Point> rows;
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string x; std::getline(s, x, ',');) f.push_back(x);
    if (f.size() < 3 || f[0].empty()) continue;
    rows[f[0]] = {std::stod(f[1]), std::stod(f[2])};
  }
  return rows;
}

struct Errors {
  int compared = 0;
  double rms_m = 0, worst_m = 0;
};
Errors against_truth(const std::map<std::string, Point>& track, const std::map<std::string, Point>& truth,
                     const std::map<std::string, Point>& only_where) {
  Errors e;
  double sum = 0;
  for (const auto& [time, t] : truth) {
    const auto it = track.find(time);
    if (it == track.end() || !only_where.contains(time)) continue;
    const double n = (it->second.lat - t.lat) * 111.2e3;
    const double east = (it->second.lon - t.lon) * 111.3e3 * std::cos(t.lat * M_PI / 180);
    sum += n * n + east * east;
    e.worst_m = std::max(e.worst_m, std::hypot(n, east));
    ++e.compared;
  }
  e.rms_m = e.compared ? std::sqrt(sum / e.compared) : 0;
  return e;
}

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

// The fastest apparent speed between consecutive points (times "2026-07-DDTHH:MM:SS.mmmZ"): the
// filter's track jumps at each fix (the saw-tooth), a smooth track moves at the vehicle's speed.
double fastest_mps(const std::map<std::string, Point>& track) {
  auto seconds = [](const std::string& t) {
    return std::stoi(t.substr(8, 2)) * 86400.0 + std::stoi(t.substr(11, 2)) * 3600.0 + std::stoi(t.substr(14, 2)) * 60.0 +
           std::stod(t.substr(17, t.size() - 18));
  };
  double fastest = 0;
  for (auto a = track.begin(), b = std::next(a); b != track.end(); ++a, ++b) {
    const double n = (b->second.lat - a->second.lat) * 111.2e3;
    const double e = (b->second.lon - a->second.lon) * 111.3e3 * std::cos(a->second.lat * M_PI / 180);
    fastest = std::max(fastest, std::hypot(n, e) / (seconds(b->first) - seconds(a->first)));
  }
  return fastest;
}

TEST(PlansdSmooth, TheSmoothedTrackOfAReplayedDriveIsCloserToTheTruthAndIsServed) {
  const auto dir = temp_dir("smooth");
  const auto session = dir / "session";
  const auto db = dir / "plans.db";
  // 6 h: GNSS for the first hour, then Transit-type fixes only, tens of minutes apart.
  const auto rec = run({PLANS_SIM, "record", "--scenario", "gnss-windows-gc-65n", "--hours", "6", "--out",
                        session.string(), "--seed", "5"});
  ASSERT_EQ(rec.status, 0) << rec.output;
  const auto replay = run({PLANSD, "--replay", session.string(), "--db", db.string(), "--track-csv",
                           (dir / "filtered.csv").string()});
  ASSERT_EQ(replay.status, 0) << replay.output;
  const auto smooth = run({PLANSCTL, "smooth", "--db", db.string(), "--csv", (dir / "smoothed.csv").string()});
  ASSERT_EQ(smooth.status, 0) << smooth.output;
  EXPECT_NE(smooth.output.find("1 run"), std::string::npos) << smooth.output;
  EXPECT_NE(smooth.output.find("(0 replaced)"), std::string::npos) << smooth.output;
  std::printf("%s", smooth.output.c_str());

  const std::string filtered_text = read_text(dir / "filtered.csv");
  const std::string smoothed_text = read_text(dir / "smoothed.csv");
  EXPECT_EQ(first_line(smoothed_text), first_line(filtered_text)) << "the header of plansd --track-csv";

  const auto truth = read_points(session / "truth.csv");
  const auto filtered = read_points(dir / "filtered.csv");
  const auto smoothed = read_points(dir / "smoothed.csv");
  // Both compared at the same times.
  const auto f = against_truth(filtered, truth, smoothed);
  const auto s = against_truth(smoothed, truth, filtered);
  std::printf("compared %d points: filtered RMS %.1f m (worst %.0f), smoothed RMS %.1f m (worst %.0f)\n", f.compared,
              f.rms_m, f.worst_m, s.rms_m, s.worst_m);
  EXPECT_EQ(f.compared, s.compared);
  EXPECT_GT(s.compared, 6 * 3600 - 100);
  EXPECT_LT(s.rms_m, 0.7 * f.rms_m);
  EXPECT_LT(s.worst_m, f.worst_m);
  // At 10 m/s throughout: the filter's track jumps by hundreds of metres at fixes, the smoothed not.
  const double jump_filtered = fastest_mps(filtered), jump_smoothed = fastest_mps(smoothed);
  std::printf("fastest apparent speed: filtered %.0f m/s, smoothed %.1f m/s\n", jump_filtered, jump_smoothed);
  EXPECT_GT(jump_filtered, 50);
  EXPECT_LT(jump_smoothed, 12);

  // Smoothing again replaces the rows rather than adding to them; a time span smooths only that.
  const auto again = run({PLANSCTL, "smooth", "--db", db.string()});
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("(" + std::to_string(smoothed.size()) + " replaced)"), std::string::npos)
      << again.output << " expected " << smoothed.size();
  const auto part = run({PLANSCTL, "smooth", "--db", db.string(), "--since", "2026-07-02T02:00:00Z", "--until",
                         "2026-07-02T03:00:00Z", "--csv", "-"});
  ASSERT_EQ(part.status, 0) << part.output;
  EXPECT_NE(part.output.find("2026-07-02T02:00:00"), std::string::npos) << part.output.substr(0, 400);
  EXPECT_EQ(part.output.find("2026-07-02T01:59:59"), std::string::npos);
  EXPECT_EQ(part.output.find("2026-07-02T03:00:01"), std::string::npos);

  // plansd live on the same file serves the smoothed track beside the filtered one.
  const int port = free_port();
  write_file(dir / "live.toml", "[can]\nenabled = false\n[receiver]\ndevice = \"\"\n[api]\nlisten = \"127.0.0.1:" +
                                    std::to_string(port) + "\"\n[storage]\ndatabase = \"" + db.string() +
                                    "\"\nretention_days = 36500\n");
  Plansd live(PLANSD, {"--config", (dir / "live.toml").string()});
  ASSERT_TRUE(live.wait_for("plansd started")) << live.log();
  int status = 0;
  const auto body = get_json(port, "/api/v1/track?smoothed=true&since=2026-07-02T04:00:00Z&limit=5", &status);
  ASSERT_EQ(status, 200);
  ASSERT_TRUE(body && (*body)["points"].size() == 5) << (body ? body->dump() : "no reply");
  for (const auto& p : (*body)["points"]) {
    const std::string t = p["time"].get<std::string>();
    const auto it = smoothed.find(t.substr(0, 23) + "Z");
    ASSERT_NE(it, smoothed.end()) << t;
    EXPECT_NEAR(p["lat_deg"].get<double>(), it->second.lat, 1e-7);
    EXPECT_NEAR(p["lon_deg"].get<double>(), it->second.lon, 1e-7);
  }
  const auto plain = get_json(port, "/api/v1/track?smoothed=false&since=2026-07-02T04:00:00Z&limit=1", &status);
  ASSERT_EQ(status, 200);
  ASSERT_TRUE(plain && (*plain)["points"].size() == 1);
  const auto it = filtered.find((*plain)["points"][0]["time"].get<std::string>().substr(0, 23) + "Z");
  ASSERT_NE(it, filtered.end());
  EXPECT_NEAR((*plain)["points"][0]["lat_deg"].get<double>(), it->second.lat, 1e-7);
  get_json(port, "/api/v1/track?smoothed=yes", &status);
  EXPECT_EQ(status, 400);  // the message naming the parameter: tests/api/test_routes.cpp
  EXPECT_EQ(live.stop(), 0) << live.log();
  fs::remove_all(dir);
}

TEST(PlansdSmooth, BadUsageAndADatabaseWithNothingToSmoothAreClearErrors) {
  const auto dir = temp_dir("smooth-bad");
  auto r = run({PLANSCTL, "smooth", "--db", (dir / "missing.db").string()});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("missing.db"), std::string::npos) << r.output;
  r = run({PLANSCTL, "smooth", "--since", "yesterday"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--since: 'yesterday'"), std::string::npos) << r.output;
  r = run({PLANSCTL, "smooth", "--frobnicate"});
  EXPECT_EQ(r.status, 2);
  r = run({PLANSCTL, "smooth", "--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("Rauch"), std::string::npos);
  // A database plansd made but holding no drive yet.
  const auto session = dir / "session";
  ASSERT_EQ(run({PLANS_SIM, "record", "--scenario", "gnss-windows-gc-65n", "--hours", "0.05", "--out",
                 session.string()}).status, 0);
  ASSERT_EQ(run({PLANSD, "--replay", session.string(), "--db", (dir / "plans.db").string()}).status, 0);
  r = run({PLANSCTL, "smooth", "--db", (dir / "plans.db").string(), "--since", "2030-01-01"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("nothing to smooth in that time span"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace plans::system_test
