// plansctl status / position / track, run as separate processes against a real ApiServer in this
// process, as a user runs them against plansd.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/json.hpp"
#include "api/server.hpp"
#include "tests/api/fixtures.hpp"
#include "run_plansctl.hpp"

namespace {

using nlohmann::json;
using plans::api::test::sample_snapshot;
using plans::tools_test::Result;



Result run(const std::vector<std::string>& args) { return plans::tools_test::run_plansctl(args); }

bool has(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

class PlansctlClient : public ::testing::Test {
 protected:
  void SetUp() override {
    server.start();
    url = "http://127.0.0.1:" + std::to_string(server.port());
  }
  void publish(double lat_deg, double lon_deg) {
    snapshot = sample_snapshot(lat_deg, lon_deg);
    publisher.publish(std::make_shared<const plans::bus::Snapshot>(snapshot));
  }
  Result ctl(std::vector<std::string> args) {
    args.insert(args.begin() + 1, {"--url", url});
    return run(args);
  }

  plans::bus::SnapshotPublisher publisher;
  plans::bus::Snapshot snapshot;
  plans::api::test::MemoryTrack track{plans::api::test::sample_track(25)};
  plans::api::ApiServer server{plans::api::ApiConfig{"127.0.0.1", 0}, publisher, &track};
  std::string url;
};

TEST_F(PlansctlClient, PositionJsonIsTheServersDocument) {
  publish(65.0, 27.0);
  const auto r = ctl({"position", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = json::parse(r.out);
  EXPECT_EQ(j, json::parse(plans::api::position_json(snapshot).dump()));
  EXPECT_EQ(j["utm"]["zone"], 35);
  EXPECT_EQ(j["time"], "2026-01-02T03:04:05.678Z");
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST_F(PlansctlClient, PositionTableAt65North) {
  publish(65.0, 27.0);
  const auto r = ctl({"position"});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* needle :
       {"time       2026-01-02T03:04:05.678Z", "65.000000°N 27.000000°E, height 123.5 m",
        "UTM        zone 35 north  E 500000.00 m  N 7208454.", "MGRS       35W",
        "heading    90.00° true  (1σ 0.50°)", "speed      36.0 km/h  (10.00 m/s)",
        "1σ         north 12.0 m, east 13.0 m, height 14.0 m", "gyro       gyrocompass",
        "status     degraded", "last fix   42.5 s ago"}) {
    EXPECT_TRUE(has(r.out, needle)) << "missing '" << needle << "' in\n" << r.out;
  }
}

TEST_F(PlansctlClient, PositionTableAt85NorthShowsUps) {
  publish(85.0, -30.0);
  const auto r = ctl({"position"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(has(r.out, "85.000000°N 30.000000°W")) << r.out;
  EXPECT_TRUE(has(r.out, "UPS        north  E ")) << r.out;
  EXPECT_FALSE(has(r.out, "UTM")) << r.out;
}

TEST_F(PlansctlClient, StatusTableListsEverySensor) {
  publish(65.0, 25.0);
  const auto r = ctl({"status"});
  EXPECT_EQ(r.status, 3) << r.err;  // degraded, like systemctl is-active's "not active"
  EXPECT_TRUE(has(r.out, "status     degraded")) << r.out;
  EXPECT_TRUE(has(r.out, "problem    mag3 silent for 12.0 s")) << r.out;
  // name, last input, rate, frames, errors (sample: rate 10+i, frames 1000+i, errors i)
  EXPECT_TRUE(has(r.out, "odometer         0.00 s   10.0 Hz        1000         0")) << r.out;
  EXPECT_TRUE(has(r.out, "mag3              never   13.0 Hz        1003         3")) << r.out;
  EXPECT_TRUE(has(r.out, "receiver         0.75 s   16.0 Hz        1006         6")) << r.out;
  for (const char* s : {"gyro", "fluxvalve", "attitude", "baro"}) {
    EXPECT_TRUE(has(r.out, std::string("\n") + s + " ")) << s << "\n" << r.out;
  }
}

TEST_F(PlansctlClient, StatusJsonIsTheServersDocument) {
  publish(65.0, 25.0);
  const auto r = ctl({"status", "--json"});
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_EQ(json::parse(r.out), json::parse(plans::api::health_json(snapshot).dump()));
}

TEST_F(PlansctlClient, TrackPagesWithTheNextSinceItPrints) {
  auto r = ctl({"track", "--limit", "10"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(has(r.out, "2026-01-02T03:04:05.678Z     65.000000    25.000000     100.0      0.0"))
      << r.out;
  EXPECT_TRUE(has(r.out, "\n10 points\n")) << r.out;
  const std::string next = "2026-01-02T03:04:15.678901Z";  // exact, µs
  EXPECT_TRUE(has(r.out, "more points follow: plansctl track --since " + next)) << r.out;
  EXPECT_FALSE(has(r.out, "03:04:15.678Z")) << r.out;  // the 11th point is on the next page

  r = ctl({"track", "--since", next, "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = json::parse(r.out);
  ASSERT_EQ(j["points"].size(), 15u);
  EXPECT_EQ(j["points"][0]["time"], "2026-01-02T03:04:15.678Z");
  EXPECT_DOUBLE_EQ(j["points"][14]["height_m"].get<double>(), 124.0);
  EXPECT_FALSE(j.contains("next_since"));
}

TEST_F(PlansctlClient, TrackWindowWithAZoneOffset) {
  const auto r = ctl({"track", "--since", "2026-01-02T05:04:10+02:00", "--until",
                      "2026-01-02T03:04:12Z", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = json::parse(r.out);
  ASSERT_EQ(j["points"].size(), 2u) << j.dump();  // 03:04:10.678 and 03:04:11.678
  EXPECT_EQ(j["points"][1]["time"], "2026-01-02T03:04:11.678Z");
}

TEST_F(PlansctlClient, HttpErrorsExit1WithTheServersText) {
  auto r = ctl({"position"});  // nothing published yet
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.err, "HTTP 503")) << r.err;
  EXPECT_TRUE(has(r.err, "no solution yet")) << r.err;
  EXPECT_TRUE(has(r.err, url)) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;

  r = ctl({"track", "--since", "2026-01-03", "--until", "2026-01-02"});
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.err, "HTTP 400")) << r.err;
  EXPECT_TRUE(has(r.err, "is after until")) << r.err;
}

TEST_F(PlansctlClient, TrackWithoutStorageExit1) {
  plans::bus::SnapshotPublisher p;
  plans::api::ApiServer bare(plans::api::ApiConfig{"127.0.0.1", 0}, p);
  bare.start();
  const auto r = run({"track", "--url", "http://127.0.0.1:" + std::to_string(bare.port())});
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.err, "no track storage configured")) << r.err;
}

TEST_F(PlansctlClient, ConnectionRefusedExit1NamingTheUrl) {
  int port = 0;
  {
    plans::bus::SnapshotPublisher p;
    plans::api::ApiServer gone(plans::api::ApiConfig{"127.0.0.1", 0}, p);
    gone.start();
    port = gone.port();
  }  // stopped: nothing listens on `port` now
  const std::string dead = "http://127.0.0.1:" + std::to_string(port);
  for (const char* cmd : {"status", "position", "track"}) {
    const auto r = run({cmd, "--url", dead});
    EXPECT_EQ(r.status, 1) << cmd;
    EXPECT_TRUE(has(r.err, "cannot reach the PLANS API at " + dead)) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST_F(PlansctlClient, UrlWithPrefixOrTrailingSlash) {
  publish(65.0, 25.0);
  EXPECT_EQ(run({"position", "--url", url + "/"}).status, 0);
  const auto r = run({"position", "--url", url + "/proxy/"});
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.err, "HTTP 404")) << r.err;
  EXPECT_TRUE(has(r.err, "no such endpoint: /proxy/api/v1/position")) << r.err;
}

TEST(PlansctlClientUsage, BadArgumentsExit2NamingThem) {
  struct Case {
    std::vector<std::string> args;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {{"position", "--url", "ftp://host"}, "--url: 'ftp://host' is not http or https"},
      {{"position", "--url", "127.0.0.1:8947"}, "--url: '127.0.0.1:8947' has no scheme"},
      {{"status", "--url", "http://host:99999"}, "has port '99999', not 1..65535"},
      {{"status", "--url", "http://:80"}, "has no host"},
      {{"status", "--url", "http://[::1"}, "unclosed '['"},
      {{"track", "--limit", "0"}, "--limit: 0 is outside [1, 10000]"},
      {{"track", "--limit", "2.5"}, "--limit: '2.5' is not a whole number"},
      {{"track", "--limit", "many"}, "--limit: 'many' is not a number"},
      {{"track", "--since", "yesterday"}, "--since: 'yesterday' is not an ISO 8601 time"},
      {{"track", "--until", "2026-01-02T03:04:05"}, "--until: '2026-01-02T03:04:05'"},
      {{"position", "--colour"}, "unknown option '--colour'"},
      {{"status", "extra"}, "unexpected argument 'extra'"},
  };
  for (const auto& c : cases) {
    const auto r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.needle;
    EXPECT_TRUE(has(r.err, c.needle)) << "stderr: " << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST(PlansctlClientUsage, HelpNamesTheEndpointAndDefaultUrl) {
  for (const char* cmd : {"status", "position", "track"}) {
    const auto r = run({cmd, "--help"});
    EXPECT_EQ(r.status, 0) << cmd;
    EXPECT_TRUE(has(r.out, std::string("usage: plansctl ") + cmd)) << r.out;
    EXPECT_TRUE(has(r.out, "http://127.0.0.1:8947")) << r.out;
  }
  const auto r = run({"--help"});
  for (const char* cmd : {"status", "position", "track"}) {
    EXPECT_TRUE(has(r.out, std::string("\n  ") + cmd + " ")) << r.out;
  }
}

}  // namespace
