// plans-sim record → plansd --replay: the whole pipeline (CAN and NMEA decoders, bus, filter) on a
// simulated drive, against the drive's truth.
#include <cmath>
#include <map>
#include <sstream>

#include "tests/system/plansd_process.hpp"

namespace plans::system_test {
namespace {

struct Row {
  double lat, lon, sn = 0, se = 0;
};
std::map<std::string, Row> read_csv(const std::filesystem::path& p, bool track) {
  std::map<std::string, Row> rows;
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string x; std::getline(s, x, ',');) f.push_back(x);
    if (f.size() < 3 || f[0].empty()) continue;
    Row r{std::stod(f[1]), std::stod(f[2])};
    if (track) r.sn = std::stod(f[6]), r.se = std::stod(f[7]);
    rows[f[0]] = r;
  }
  return rows;
}

TEST(PlansdReplay, ASimulatedSessionNavigatesWithinTheFiltersOwnUncertaintyAndRepeatsExactly) {
  const auto dir = temp_dir("replay");
  const auto rec = run({PLANS_SIM, "record", "--scenario", "gnss-windows-gc-65n", "--hours", "3", "--out",
                        (dir / "session").string(), "--seed", "7"});
  ASSERT_EQ(rec.status, 0) << rec.output;
  const auto check = run({PLANSD, "--check-config", (dir / "session" / "session.toml").string()});
  EXPECT_EQ(check.status, 0) << check.output;
  const auto a = run({PLANSD, "--replay", (dir / "session").string(), "--track-csv", (dir / "a.csv").string()});
  ASSERT_EQ(a.status, 0) << a.output;
  EXPECT_NE(a.output.find("real time"), std::string::npos) << a.output;
  const auto b = run({PLANSD, "--replay", (dir / "session").string(), "--track-csv", (dir / "b.csv").string()});
  ASSERT_EQ(b.status, 0);
  const std::string ta = read_text(dir / "a.csv"), tb = read_text(dir / "b.csv");
  EXPECT_EQ(ta, tb) << "the same recording must give a byte-identical track";
  EXPECT_EQ(ta.substr(0, ta.find('\n')), "time,lat_deg,lon_deg,height_m,heading_deg,speed_mps,sigma_north_m,sigma_east_m");

  const auto track = read_csv(dir / "a.csv", true);
  const auto truth = read_csv(dir / "session" / "truth.csv", false);
  int compared = 0, inside = 0;
  double worst = 0;
  for (const auto& [time, t] : truth) {
    const auto it = track.find(time);
    if (it == track.end()) continue;
    const double n = (it->second.lat - t.lat) * 111.2e3;
    const double e = (it->second.lon - t.lon) * 111.3e3 * std::cos(t.lat * M_PI / 180);
    const double m2 = n * n / (it->second.sn * it->second.sn) + e * e / (it->second.se * it->second.se);
    ++compared;
    if (m2 <= 11.83) ++inside;  // χ²₂ 99.73 %: the "3σ" ellipse
    worst = std::max(worst, std::hypot(n, e));
  }
  std::printf("compared %d track points: %.3f inside the 3-sigma ellipse, worst %.0f m\n", compared,
              static_cast<double>(inside) / compared, worst);
  EXPECT_GT(compared, 3 * 3600 - 10);
  EXPECT_GE(static_cast<double>(inside) / compared, 0.95);
  std::filesystem::remove_all(dir);
}

TEST(PlansdReplay, BadUsageAndMissingSessionsAreClearErrors) {
  const auto dir = temp_dir("replay-bad");
  auto r = run({PLANSD, "--replay", (dir / "nothing").string()});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("can.log"), std::string::npos) << r.output;
  r = run({PLANSD, "--track-csv", "x.csv"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--track-csv needs --replay"), std::string::npos) << r.output;
  r = run({PLANSD, "--frobnicate"});
  EXPECT_EQ(r.status, 2);
  r = run({PLANSD, "--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.output.find("--replay DIR"), std::string::npos);
  write_file(dir / "bad.toml", "[filter]\ngate_sigma = 3\n[api]\nlisten = \"x\"\n");
  r = run({PLANSD, "--check-config", (dir / "bad.toml").string()});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("bad.toml:2:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("bad.toml:4:"), std::string::npos) << r.output;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace plans::system_test
