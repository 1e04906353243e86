// The API through a real server on 127.0.0.1 and cpp-httplib's client, as a dashboard talks to it.
#include "api/server.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/time.hpp"
#include "tests/api/fixtures.hpp"

namespace plans::api {
namespace {

using nlohmann::json;
using test::sample_snapshot;

class Server : public ::testing::Test {
 protected:
  void SetUp() override { server.start(); }

  httplib::Client client() const {
    httplib::Client c("127.0.0.1", server.port());
    c.set_connection_timeout(5);
    c.set_read_timeout(10);
    return c;
  }
  void publish(double lat_deg, double lon_deg) {
    publisher.publish(std::make_shared<const bus::Snapshot>(sample_snapshot(lat_deg, lon_deg)));
  }
  // A GET that must answer with JSON; returns the status and the parsed body.
  std::pair<int, json> get(const std::string& target) const {
    auto res = client().Get(target);
    if (!res) {
      ADD_FAILURE() << target << ": " << httplib::to_string(res.error());
      return {0, json()};
    }
    EXPECT_EQ(res->get_header_value("Content-Type"), "application/json") << target;
    return {res->status, json::parse(res->body)};
  }

  bus::SnapshotPublisher publisher;
  test::MemoryTrack track{test::sample_track(25)};
  ApiServer server{ApiConfig{"127.0.0.1", 0}, publisher, &track};
};

TEST_F(Server, BindsAnEphemeralPort) {
  EXPECT_GT(server.port(), 0);
  EXPECT_LE(server.port(), 65535);
}

TEST_F(Server, BeforeTheFirstSnapshot503) {
  for (const char* path : {"/api/v1/position", "/api/v1/state", "/api/v1/health"}) {
    const auto [status, body] = get(path);
    EXPECT_EQ(status, 503) << path;
    EXPECT_EQ(body, json({{"error", "no solution yet"}})) << path;
  }
}

TEST_F(Server, PositionAt65NorthHasUtm) {
  publish(65.0, 27.0);
  const auto [status, j] = get("/api/v1/position");
  ASSERT_EQ(status, 200) << j.dump();
  EXPECT_EQ(j["time"], "2026-01-02T03:04:05.678Z");
  EXPECT_NEAR(j["lat_deg"].get<double>(), 65.0, 1e-12);
  EXPECT_NEAR(j["lon_deg"].get<double>(), 27.0, 1e-12);
  EXPECT_DOUBLE_EQ(j["height_m"].get<double>(), 123.5);
  EXPECT_NEAR(j["heading_deg"].get<double>(), 90.0, 1e-12);
  EXPECT_DOUBLE_EQ(j["speed_mps"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(j["speed_kmh"].get<double>(), 36.0);
  EXPECT_DOUBLE_EQ(j["sigma"]["north_m"].get<double>(), 12.0);
  EXPECT_DOUBLE_EQ(j["sigma"]["east_m"].get<double>(), 13.0);
  EXPECT_DOUBLE_EQ(j["sigma"]["height_m"].get<double>(), 14.0);
  EXPECT_NEAR(j["sigma"]["heading_deg"].get<double>(), 0.5, 1e-12);
  EXPECT_EQ(j["utm"]["zone"], 35);
  EXPECT_EQ(j["utm"]["hemisphere"], "N");
  EXPECT_NEAR(j["utm"]["easting_m"].get<double>(), 500000.0, 1e-6);
  EXPECT_NEAR(j["utm"]["northing_m"].get<double>(), 0.9996 * 7211339.1, 0.5);
  EXPECT_FALSE(j.contains("ups"));
  EXPECT_EQ(j["gyro_mode"], "gyrocompass");
  EXPECT_EQ(j["status"], "degraded");
  EXPECT_DOUBLE_EQ(j["last_fix_age_s"].get<double>(), 42.5);
}

TEST_F(Server, PositionAt85NorthHasUps) {
  publish(85.0, 0.0);
  const auto [status, j] = get("/api/v1/position");
  ASSERT_EQ(status, 200);
  EXPECT_FALSE(j.contains("utm"));
  EXPECT_EQ(j["ups"]["hemisphere"], "N");
  EXPECT_FALSE(j["ups"].contains("zone"));
  EXPECT_NEAR(j["ups"]["easting_m"].get<double>(), 2000000.0, 1e-6);  // on the 0° meridian
  EXPECT_NEAR(j["ups"]["northing_m"].get<double>(), 2000000.0 - 555457.39, 0.01);
}

TEST_F(Server, StateAndHealth) {
  publish(65.0, 25.0);
  auto [status, state] = get("/api/v1/state");
  ASSERT_EQ(status, 200);
  ASSERT_EQ(state["states"].size(), 8u);
  EXPECT_EQ(state["states"][2], "magnetic_heading_rad");
  EXPECT_DOUBLE_EQ(state["x"][6].get<double>(), 6.5);
  EXPECT_DOUBLE_EQ(state["P"][3][5].get<double>(), 35.0);
  EXPECT_EQ(state["gyro_mode"], "gyrocompass");
  EXPECT_EQ(state["time"], "2026-01-02T03:04:05.678Z");

  auto [hstatus, health] = get("/api/v1/health");
  ASSERT_EQ(hstatus, 200);
  EXPECT_EQ(health["status"], "degraded");
  EXPECT_EQ(health["sensors"].size(), 7u);
  EXPECT_EQ(health["sensors"]["receiver"]["frames"], 1006);
  EXPECT_TRUE(health["sensors"]["mag3"]["last_age_s"].is_null());
  EXPECT_EQ(health["problems"][0], "mag3 silent for 12.0 s");
}

TEST_F(Server, HeadAnswersWithoutABody) {
  publish(65.0, 25.0);
  const auto res = client().Head("/api/v1/position");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_TRUE(res->body.empty());
}

TEST_F(Server, UnknownPathIs404Json) {
  publish(65.0, 25.0);
  for (const char* path : {"/", "/api/v1/nothing", "/index.html", "/api/v1/position/.."}) {
    const auto [status, body] = get(path);
    EXPECT_EQ(status, 404) << path;
    EXPECT_TRUE(body.contains("error")) << body.dump();
  }
  const auto res = client().Post("/api/v1/nothing", "{}", "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 404);
  EXPECT_NE(json::parse(res->body)["error"].get<std::string>().find("/api/v1/nothing"),
            std::string::npos);
}

TEST_F(Server, WrongMethodIs405WithAllow) {
  publish(65.0, 25.0);
  auto c = client();
  std::vector<httplib::Result> results;
  results.push_back(c.Post("/api/v1/position", "{\"lat_deg\": 1}", "application/json"));
  results.push_back(c.Put("/api/v1/state", "x", "text/plain"));
  results.push_back(c.Delete("/api/v1/track"));
  results.push_back(c.Patch("/api/v1/health", "x", "text/plain"));
  results.push_back(c.Options("/api/v1/position"));
  for (auto& res : results) {
    ASSERT_TRUE(res) << httplib::to_string(res.error());
    EXPECT_EQ(res->status, 405);
    EXPECT_EQ(res->get_header_value("Allow"), "GET, HEAD");
    EXPECT_EQ(res->get_header_value("Content-Type"), "application/json");
    EXPECT_NE(json::parse(res->body)["error"].get<std::string>().find("not allowed"),
              std::string::npos);
  }
  // The position did not change.
  EXPECT_NEAR(get("/api/v1/position").second["lat_deg"].get<double>(), 65.0, 1e-12);
}

// An fd closed on scope exit.
struct Socket {
  int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ~Socket() {
    if (fd >= 0) ::close(fd);
  }
};

// Sends raw bytes and returns everything the server answers until it closes the connection.
std::string raw_exchange(int port, const std::string& request) {
  Socket s;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(s.fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) return "";
  (void)::send(s.fd, request.data(), request.size(), MSG_NOSIGNAL);
  std::string reply;
  char buf[4096];
  for (ssize_t n; (n = ::recv(s.fd, buf, sizeof buf, 0)) > 0;) {
    reply.append(buf, static_cast<std::size_t>(n));
  }
  return reply;
}

TEST_F(Server, AMalformedRequestGetsA400JsonError) {
  const std::string reply =
      raw_exchange(server.port(),
                   "BREW /api/v1/position HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(reply.rfind("HTTP/1.1 400", 0), 0u) << reply;
  EXPECT_NE(reply.find("Content-Type: application/json"), std::string::npos) << reply;
  EXPECT_NE(reply.find("{\"error\":\"bad request"), std::string::npos) << reply;
}

TEST_F(Server, TrackWithoutStorageIs503) {
  bus::SnapshotPublisher p;
  ApiServer bare(ApiConfig{"127.0.0.1", 0}, p);
  bare.start();
  httplib::Client c("127.0.0.1", bare.port());
  const auto res = c.Get("/api/v1/track");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 503);
  EXPECT_EQ(json::parse(res->body), json({{"error", "no track storage configured"}}));
}

TEST_F(Server, TrackBadParametersAre400) {
  for (const auto& [target, needle] : std::vector<std::pair<std::string, std::string>>{
           {"/api/v1/track?limit=0", "limit: '0'"},
           {"/api/v1/track?limit=abc", "limit: 'abc' is not an integer in 1..10000"},
           {"/api/v1/track?since=2026-13-01T00:00:00Z", "since: '2026-13-01T00:00:00Z'"},
           {"/api/v1/track?until=noon", "until: 'noon'"},
           {"/api/v1/track?since=2026-01-03&until=2026-01-02", "is after until"},
           {"/api/v1/track?sinse=2026-01-03", "unknown parameter 'sinse'"},
       }) {
    const auto [status, body] = get(target);
    EXPECT_EQ(status, 400) << target;
    EXPECT_NE(body["error"].get<std::string>().find(needle), std::string::npos) << body.dump();
  }
}

TEST_F(Server, TrackPagesThroughTheWholeTrack) {
  std::vector<std::string> times;
  std::string since;
  int pages = 0;
  for (;;) {
    httplib::Params params{{"limit", "10"}};
    if (!since.empty()) params.emplace("since", since);
    const auto res = client().Get("/api/v1/track", params, httplib::Headers{});
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
    const auto j = json::parse(res->body);
    ++pages;
    for (const auto& p : j["points"]) {
      // The index encoded in the point matches its position in the whole track.
      const auto i = static_cast<double>(times.size());
      EXPECT_DOUBLE_EQ(p["height_m"].get<double>(), 100.0 + i);
      EXPECT_DOUBLE_EQ(p["speed_mps"].get<double>(), 0.5 * i);
      times.push_back(p["time"]);
    }
    if (!j.contains("next_since")) break;
    since = j["next_since"];
    ASSERT_LT(pages, 10) << "pagination does not end";
  }
  EXPECT_EQ(pages, 3);  // 10 + 10 + 5
  ASSERT_EQ(times.size(), 25u);
  EXPECT_EQ(std::set<std::string>(times.begin(), times.end()).size(), 25u);  // no repeats
  EXPECT_EQ(times.front(), "2026-01-02T03:04:05.678Z");
  EXPECT_EQ(times.back(), "2026-01-02T03:04:29.678Z");
}

TEST_F(Server, TrackWindowWithOffsetsInTheQuery) {
  // "+" must be escaped in a URL; httplib's Params escapes it. Points 5..9 (03:04:10.678–:14.678).
  const auto res = client().Get(
      "/api/v1/track",
      httplib::Params{{"since", "2026-01-02T04:04:10+01:00"}, {"until", "2026-01-02T03:04:15Z"}},
      httplib::Headers{});
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200) << res->body;
  const auto j = json::parse(res->body);
  ASSERT_EQ(j["points"].size(), 5u) << j.dump();
  EXPECT_EQ(j["points"][0]["time"], "2026-01-02T03:04:10.678Z");
  EXPECT_EQ(j["points"][4]["time"], "2026-01-02T03:04:14.678Z");
  EXPECT_FALSE(j.contains("next_since"));
}

TEST_F(Server, ConcurrentReadersWhileTheFilterPublishes) {
  constexpr int kSnapshots = 10000;
  // Snapshot i carries i in several fields: a reader that saw fields of two different snapshots (a
  // torn read) would find them disagree, and one that saw i go down would have read stale data.
  const auto snapshot = [](int i) {
    auto s = sample_snapshot(60.0 + i * 1e-4, 25.0);
    s.solution.speed_mps = i;
    s.x(6) = i;
    s.P(6, 6) = 2.0 * i;
    s.sensors[0].frames = static_cast<std::uint64_t>(i);
    s.bus.delivered = static_cast<std::uint64_t>(i);
    return std::make_shared<const bus::Snapshot>(std::move(s));
  };
  publisher.publish(snapshot(0));
  std::atomic<bool> done{false};
  std::thread filter([&] {
    for (int i = 1; i <= kSnapshots; ++i) {
      publisher.publish(snapshot(i));
      if (i % 50 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    done = true;
  });
  std::mutex mutex;
  std::vector<std::string> failures;
  std::atomic<int> requests{0};
  std::vector<std::thread> readers;
  for (int r = 0; r < 6; ++r) {
    readers.emplace_back([&, r] {
      const auto fail = [&](const std::string& why) {
        const std::lock_guard lock(mutex);
        failures.push_back("reader " + std::to_string(r) + ": " + why);
      };
      httplib::Client c("127.0.0.1", server.port());
      c.set_keep_alive(r % 2 == 0);  // both reused and fresh connections
      const char* path = r % 3 == 0 ? "/api/v1/position" : r % 3 == 1 ? "/api/v1/state"
                                                                        : "/api/v1/health";
      double last = 0;
      for (int mine = 0; !done || mine < 20; ++mine) {
        const auto res = c.Get(path);
        ++requests;
        if (!res) return fail(std::string("request failed: ") + httplib::to_string(res.error()));
        if (res->status != 200) {
          return fail("status " + std::to_string(res->status) + ": " + res->body);
        }
        const auto j = json::parse(res->body);
        double seq = 0;
        bool consistent = true;
        if (r % 3 == 0) {
          seq = j["speed_mps"].get<double>();
          consistent = std::abs(j["lat_deg"].get<double>() - (60.0 + seq * 1e-4)) < 1e-9;
        } else if (r % 3 == 1) {
          seq = j["x"][6].get<double>();
          consistent = j["P"][6][6].get<double>() == 2.0 * seq;
        } else {
          seq = j["sensors"]["odometer"]["frames"].get<double>();
          consistent = j["bus"]["delivered"].get<double>() == seq;
        }
        if (!consistent) return fail("torn document " + res->body);
        if (seq < last) {
          return fail("went back from " + std::to_string(last) + " to " + std::to_string(seq));
        }
        last = seq;
      }
    });
  }
  filter.join();
  for (auto& t : readers) t.join();
  EXPECT_TRUE(failures.empty()) << failures.front();
  EXPECT_GE(requests, 120);
  // After the last publish, every endpoint shows the last snapshot.
  EXPECT_DOUBLE_EQ(get("/api/v1/position").second["speed_mps"].get<double>(), kSnapshots);
  EXPECT_DOUBLE_EQ(get("/api/v1/state").second["x"][6].get<double>(), kSnapshots);
}

TEST(ApiServerLifecycle, StopIsIdempotentAndImmediateAfterStart) {
  bus::SnapshotPublisher p;
  for (int i = 0; i < 20; ++i) {
    ApiServer s(ApiConfig{"127.0.0.1", 0}, p);
    s.start();
    s.stop();
    s.stop();
  }
  ApiServer never_started(ApiConfig{"127.0.0.1", 0}, p);
  never_started.stop();
  EXPECT_EQ(never_started.port(), 0);
}

TEST(ApiServerLifecycle, AfterStopTheServerRefusesConnections) {
  bus::SnapshotPublisher p;
  ApiServer s(ApiConfig{"127.0.0.1", 0}, p);
  s.start();
  const int port = s.port();
  httplib::Client c("127.0.0.1", port);
  ASSERT_TRUE(c.Get("/api/v1/position"));
  s.stop();
  const auto res = c.Get("/api/v1/position");
  EXPECT_FALSE(res);
  EXPECT_EQ(res.error(), httplib::Error::Connection);
}

TEST(ApiServerLifecycle, StartTwiceIsALogicError) {
  bus::SnapshotPublisher p;
  ApiServer s(ApiConfig{"127.0.0.1", 0}, p);
  s.start();
  EXPECT_THROW(s.start(), std::logic_error);
}

TEST(ApiServerLifecycle, ABusyPortIsAnErrorNamingIt) {
  bus::SnapshotPublisher p;
  ApiServer first(ApiConfig{"127.0.0.1", 0}, p);
  first.start();
  ApiServer second(ApiConfig{"127.0.0.1", first.port()}, p);
  try {
    second.start();
    FAIL() << "bound a port already in use";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(first.port())),
              std::string::npos)
        << e.what();
  }
}

TEST(ApiServerLifecycle, BadConfigIsRejected) {
  bus::SnapshotPublisher p;
  ApiServer bad_port(ApiConfig{"127.0.0.1", 70000}, p);
  EXPECT_THROW(bad_port.start(), std::invalid_argument);
  ApiServer bad_host(ApiConfig{"not-an-address.invalid", 0}, p);
  try {
    bad_host.start();
    FAIL() << "listened on an unresolvable host";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not-an-address.invalid"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace plans::api
