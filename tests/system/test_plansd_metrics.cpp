// GET /metrics of a running plansd, parsed by the Prometheus project's own parser (Debian's
// python3-prometheus-client, text_string_to_metric_families): every family well-formed and named
// plans_*, and the counters moving with what plansd was given (receiver sentences, fused fixes,
// API answers by status, storage rows, filter steps).
#include <pty.h>

#include <cmath>
#include <map>
#include <thread>

#include "bridges/nmea/encoder.hpp"
#include "tests/system/plansd_process.hpp"

namespace plans::system_test {
namespace {

// A GGA + RMC cycle with UTC, as a receiver gives it each second.
std::string cycle(double tod, double lat, double lon) {
  nmea::Gga g;
  g.time_of_day_s = tod, g.lat_deg = lat, g.lon_deg = lon, g.fix_quality = 1, g.satellites = 9, g.hdop = 1.0;
  g.alt_msl_m = 70.0, g.geoid_sep_m = 0.0;
  nmea::Rmc r;
  r.time_of_day_s = tod, r.valid = true, r.lat_deg = lat, r.lon_deg = lon, r.speed_mps = 0.0, r.track_deg = 0.0;
  r.date = nmea::Date{2026, 12, 14};
  return nmea::encode(g) + "\r\n" + nmea::encode(r) + "\r\n";
}

// The parser's view of /metrics: "name{k=v,...}" → value, or the parser's error in "error".
std::map<std::string, double> scrape(int port, const std::filesystem::path& dir) {
  const auto text = dir / "metrics.txt";
  const auto r = run({"curl", "-sf", "-o", text.string(), "-w", "%{content_type}",
                      "http://127.0.0.1:" + std::to_string(port) + "/metrics"});
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output, "text/plain; version=0.0.4; charset=utf-8");
  const auto script = dir / "parse.py";
  write_file(script, R"(import json, math, sys
from prometheus_client.parser import text_string_to_metric_families
out = {}
for family in text_string_to_metric_families(open(sys.argv[1]).read()):
    assert family.name.startswith("plans_"), family.name
    assert family.documentation, family.name
    for s in family.samples:
        labels = ",".join("%s=%s" % kv for kv in sorted(s.labels.items()))
        out["%s{%s}" % (s.name, labels)] = s.value if math.isfinite(s.value) else str(s.value)
print(json.dumps(out))
)");
  // Debian's python3 (with python3-prometheus-client), not whatever python3 is first on PATH.
  const auto parsed = run({"/usr/bin/python3", script.string(), text.string()});
  EXPECT_EQ(parsed.status, 0) << parsed.output << read_text(text);
  std::map<std::string, double> m;
  if (parsed.status != 0) return m;
  const auto j = nlohmann::json::parse(parsed.output);
  for (const auto& [k, v] : j.items()) m[k] = v.is_number() ? v.get<double>() : std::nan("");  // "nan", "inf"
  return m;
}

// The sample `key` ("name{label=value,...}"), or a failure that lists the samples there are.
double sample(const std::map<std::string, double>& m, const std::string& key) {
  if (const auto it = m.find(key); it != m.end()) return it->second;
  std::string keys;
  for (const auto& [k, v] : m) keys += "\n  " + k;
  ADD_FAILURE() << "no sample " << key << " among:" << keys;
  return std::nan("");
}

TEST(PlansdMetrics, PrometheusParsesThemAndTheyCount) {
  const auto dir = temp_dir("metrics");
  int master = -1, slave = -1;
  char name[256];
  ASSERT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
  ::fcntl(master, F_SETFD, FD_CLOEXEC);
  ::fcntl(master, F_SETFL, O_NONBLOCK);
  ::fcntl(slave, F_SETFD, FD_CLOEXEC);
  const int port = free_port();
  write_file(dir / "plansd.toml", "[can]\nenabled = false\n[receiver]\ndevice = \"" + std::string(name) +
                                      "\"\nbaud = 9600\n[api]\nlisten = \"127.0.0.1:" + std::to_string(port) +
                                      "\"\n[storage]\ndatabase = \"" + (dir / "plans.db").string() + "\"\n");
  Plansd d(PLANSD, {"--config", (dir / "plansd.toml").string()});
  ASSERT_TRUE(d.wait_for("plansd started")) << d.log();
  // At once after the start, perhaps before the filter thread's first snapshot: not initialised,
  // and no sentence counted if the per-sensor families are there yet.
  auto m = scrape(port, dir);
  EXPECT_EQ(sample(m, "plans_solution_initialised{}"), 0);
  if (m.count("plans_sensor_frames_total{sensor=receiver}")) {
    EXPECT_EQ(m.at("plans_sensor_frames_total{sensor=receiver}"), 0);
  }

  double tod = 12 * 3600.0;
  for (int i = 0; i < 5; ++i, tod += 1.0) {
    const std::string c = cycle(tod, 74.7, -95.0);
    ASSERT_EQ(::write(master, c.data(), c.size()), static_cast<ssize_t>(c.size()));
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
  ASSERT_TRUE(wait_json(port, "/api/v1/position", [](const auto& j) { return j["lat_deg"].is_number(); })) << d.log();
  int status = 0;
  EXPECT_FALSE(get_json(port, "/api/v1/nowhere", &status));
  EXPECT_EQ(status, 404);
  std::this_thread::sleep_for(std::chrono::seconds(2));  // a storage commit
  m = scrape(port, dir);
  EXPECT_GE(sample(m, "plans_sensor_frames_total{sensor=receiver}"), 10);
  EXPECT_EQ(sample(m, "plans_sensor_errors_total{sensor=receiver}"), 0);
  EXPECT_EQ(sample(m, "plans_sensor_frames_total{sensor=gyro}"), 0);
  EXPECT_GE(sample(m, "plans_fusion_accepted_total{type=gnss_position}"), 1);
  EXPECT_TRUE(m.contains("plans_fusion_rejected_total{type=transit}"));
  EXPECT_EQ(sample(m, "plans_solution_initialised{}"), 1);
  EXPECT_GT(sample(m, "plans_position_sigma_meters{axis=north}"), 0);
  EXPECT_GT(sample(m, "plans_heading_sigma_degrees{}"), 0);
  EXPECT_GE(sample(m, "plans_api_requests_total{code=200}"), 2);
  EXPECT_GE(sample(m, "plans_api_requests_total{code=404}"), 1);
  EXPECT_GE(sample(m, "plans_filter_step_seconds_count{}"), 10);
  EXPECT_GT(sample(m, "plans_filter_step_seconds_sum{}"), 0);
  EXPECT_GE(sample(m, "plans_storage_rows_written_total{}"), 1);
  EXPECT_TRUE(m.contains("plans_storage_rows_waiting{}"));
  EXPECT_EQ(sample(m, "plans_bus_overflow_total{}"), 0);
  EXPECT_EQ(sample(m, "plans_bus_queue_capacity{}"), 4096);
  EXPECT_EQ(sample(m, "plans_api_stream_clients{}"), 0);
  EXPECT_EQ(d.stop(), 0) << d.log();
  ::close(master);
  ::close(slave);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace plans::system_test
