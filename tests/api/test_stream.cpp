// The live stream (GET /api/v1/stream): the hub's bounded queues, and a real server on 127.0.0.1
// read by raw sockets: the first frames, events and fixes as they are published, the 1 Hz
// position, the bound on clients (503 past it), a client that stops reading dropped without the
// publisher waiting, and ordinary requests answered while the stream has all its clients.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/server.hpp"
#include "tests/api/fixtures.hpp"
#include "tests/api/socket_client.hpp"

namespace plans::api {
namespace {

using namespace std::chrono_literals;
using namespace test;  // socket_client.hpp

constexpr const char* kGetStream = "GET /api/v1/stream HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";

TEST(StreamHub, BoundsSubscribersAndDropsOnesThatFallBehind) {
  StreamHub hub(2, 4);
  auto a = hub.subscribe(), b = hub.subscribe();
  ASSERT_TRUE(a && b);
  EXPECT_FALSE(hub.subscribe());
  for (int i = 0; i < 4; ++i) hub.publish("event", Json{{"i", i}});
  auto got = a->take(0ms);
  ASSERT_TRUE(got);
  ASSERT_EQ(got->size(), 4u);
  EXPECT_EQ((*got)[0], "event: event\ndata: {\"i\":0}\n\n");
  hub.publish("event", Json{{"i", 4}});  // a has room again, b (never read) overflows
  EXPECT_FALSE(a->dropped());
  EXPECT_TRUE(b->dropped());
  EXPECT_FALSE(b->take(0ms));
  EXPECT_EQ(hub.dropped(), 1);
  hub.unsubscribe(b);
  EXPECT_TRUE(hub.subscribe());
}

TEST(StreamHub, FramesAreOneLineOfJson) {
  EXPECT_EQ(sse_frame("event", Json{{"detail", "two\nlines"}}), "event: event\ndata: {\"detail\":\"two\\nlines\"}\n\n");
}

class Stream : public ::testing::Test {
 protected:
  void start(int max_clients = 16) {
    ApiConfig config;
    config.host = "127.0.0.1";
    config.port = 0;
    config.max_stream_clients = max_clients;
    config.connections.write_timeout = 500ms;
    server = std::make_unique<ApiServer>(config, publisher, nullptr);
    publisher.publish(std::make_shared<const bus::Snapshot>(test::sample_snapshot(65.0, 25.0)));
    server->start();
  }
  std::unique_ptr<Conn> subscribe() const {
    auto c = std::make_unique<Conn>(server->port());
    EXPECT_TRUE(c->send(kGetStream));
    return c;
  }
  // Reads the stream until `needle` has come (true) or the timeout passes.
  static bool read_until(const Conn& c, std::string& got, const std::string& needle, std::chrono::milliseconds t) {
    got += c.read_until(t, nullptr, [&](const std::string& more) { return (got + more).find(needle) != std::string::npos; });
    return got.find(needle) != std::string::npos;
  }
  // The JSON of the first `event: NAME` frame in what was read.
  static nlohmann::json data_of(const std::string& got, const std::string& name) {
    const auto at = got.find("event: " + name + "\ndata: ");
    if (at == std::string::npos) return nullptr;
    const auto begin = at + name.size() + 14;
    return nlohmann::json::parse(got.substr(begin, got.find('\n', begin) - begin));
  }

  bus::SnapshotPublisher publisher;
  std::unique_ptr<ApiServer> server;
};

TEST_F(Stream, FirstFramesThenEventsFixesAndPositionEachSecond) {
  start();
  const auto c = subscribe();
  std::string got;
  ASSERT_TRUE(read_until(*c, got, "event: position\n", 3000ms)) << got;
  EXPECT_EQ(status_line(got), "HTTP/1.1 200 OK");
  EXPECT_NE(got.find("Content-Type: text/event-stream"), std::string::npos) << got;
  EXPECT_EQ(data_of(got, "health")["status"], "degraded");
  EXPECT_NEAR(data_of(got, "position")["lat_deg"].get<double>(), 65.0, 1e-9);

  got.clear();
  publish_event(server->stream(), std::nullopt, "dg_reset", "heading adjusted by 0.5 deg");
  ASSERT_TRUE(read_until(*c, got, "event: event\n", 2000ms)) << got;
  EXPECT_EQ(data_of(got, "event"), nlohmann::json::parse(R"({"time":null,"kind":"dg_reset","detail":"heading adjusted by 0.5 deg"})"));

  nav::FixReport f;
  f.sequence = 7;
  f.type = nav::Fusion::transit;
  f.lat_rad = 65.001 * geodesy::deg;
  f.lon_rad = 25.002 * geodesy::deg;
  f.sigma_m = 35.4;
  f.test_ratio = 2.5;
  f.reason = "failed the gate";
  got.clear();
  publish_fix(server->stream(), f, bus::UtcTime{} + std::chrono::hours(24 * 365 * 57));
  ASSERT_TRUE(read_until(*c, got, "event: fix\n", 2000ms)) << got;
  const auto fix = data_of(got, "fix");
  EXPECT_EQ(fix["source"], "transit");
  EXPECT_NEAR(fix["lat_deg"].get<double>(), 65.001, 1e-9);
  EXPECT_EQ(fix["accepted"], false);
  EXPECT_EQ(fix["reason"], "failed the gate");
  EXPECT_EQ(fix["sequence"], 7);
  EXPECT_TRUE(fix["time"].is_string());

  // The position again within about a second (the ticker's 1 Hz).
  got.clear();
  const auto t0 = Clock::now();
  ASSERT_TRUE(read_until(*c, got, "event: position\n", 2500ms)) << got;
  EXPECT_LT(Clock::now() - t0, 2000ms);
}

TEST_F(Stream, PastMaxStreamClients503AndOrdinaryRequestsStillAnswered) {
  start(3);
  std::vector<std::unique_ptr<Conn>> clients;
  for (int i = 0; i < 3; ++i) {
    clients.push_back(subscribe());
    std::string got;
    ASSERT_TRUE(read_until(*clients.back(), got, "event: health\n", 3000ms)) << i << got;
  }
  const auto extra = subscribe();
  const std::string r = extra->read_response(3000ms);
  EXPECT_EQ(status_line(r), "HTTP/1.1 503 Service Unavailable") << r;
  EXPECT_NE(r.find("max_stream_clients"), std::string::npos) << r;
  // The stream's clients do not hold the workers of ordinary requests.
  for (int i = 0; i < 20; ++i) {
    Conn c(server->port());
    c.send("GET /api/v1/position HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
    ASSERT_EQ(status_line(c.read_response(1000ms)), "HTTP/1.1 200 OK") << i;
  }
  // A client that goes frees its place.
  clients.pop_back();
  std::string got;
  for (int i = 0; i < 30 && got.find("event: health") == std::string::npos; ++i) {
    std::this_thread::sleep_for(100ms);
    got = subscribe()->read_until(1000ms, nullptr, [](const std::string& s) {
      return s.find("event: health") != std::string::npos || s.find("503") != std::string::npos;
    });
  }
  EXPECT_NE(got.find("event: health"), std::string::npos) << got;
}

// A subscriber that never reads: its socket buffers fill, then its queue; it is dropped and its
// connection closed, while publishing never waits for it.
TEST_F(Stream, ASlowClientIsDroppedNotWaitedFor) {
  start();
  const auto slow = subscribe();
  std::string got;
  ASSERT_TRUE(read_until(*subscribe(), got, "event: health\n", 3000ms));  // both subscribed by now
  const std::string detail(4000, 'x');
  const auto t0 = Clock::now();
  int published = 0;
  Clock::duration longest{};
  while (server->stream().dropped() == 0 && Clock::now() - t0 < 20s) {
    const auto p0 = Clock::now();
    publish_event(server->stream(), std::nullopt, "sensor_fault", detail);
    longest = std::max(longest, Clock::now() - p0);
    ++published;
  }
  EXPECT_GE(server->stream().dropped(), 1) << published << " frames published";
  EXPECT_LT(longest, 250ms) << "a publish waited for a subscriber";
  // Its connection is closed (after what was in flight), and it no longer counts.
  bool closed = false;
  slow->read_to_close(10000ms, &closed);
  EXPECT_TRUE(closed);
  for (int i = 0; i < 50 && server->stream().clients() != 0; ++i) std::this_thread::sleep_for(100ms);
  EXPECT_EQ(server->stream().clients(), 0);
}

TEST_F(Stream, StopClosesStreams) {
  start();
  const auto c = subscribe();
  std::string got;
  ASSERT_TRUE(read_until(*c, got, "event: health\n", 3000ms));
  const auto t0 = Clock::now();
  server->stop();
  EXPECT_LT(Clock::now() - t0, 2000ms);
  bool closed = false;
  c->read_to_close(3000ms, &closed);
  EXPECT_TRUE(closed);
}

}  // namespace
}  // namespace plans::api
