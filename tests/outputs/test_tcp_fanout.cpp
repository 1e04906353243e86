// outputs/tcp_fanout: many clients, a client that stops reading is dropped while the others keep
// receiving, junk and over-long lines cost nothing, past max_clients a client is closed at once.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <thread>
#include <vector>

#include "outputs/tcp_fanout.hpp"
#include "tests/outputs/client.hpp"

namespace plans::outputs {
namespace {

using namespace std::chrono_literals;

// Greets, echoes each line as "echo: LINE", and every tick sends `burst` bytes to everyone.
class Echo : public FanoutHandler {
 public:
  TcpFanout* fanout = nullptr;
  std::atomic<std::size_t> burst{0};
  std::atomic<int> lines{0}, closes{0};
  void on_connect(ClientId id) override { fanout->send(id, "hello\r\n"); }
  void on_line(ClientId id, std::string_view line) override {
    ++lines;
    fanout->send(id, "echo: " + std::string(line) + "\r\n");
  }
  void on_close(ClientId) override { ++closes; }
  void on_tick(std::chrono::steady_clock::time_point) override {
    if (const std::size_t n = burst) {
      const std::string data(n - 2, 'x');
      fanout->for_each_client([&](ClientId id) { fanout->send(id, data + "\r\n"); });
    }
  }
};

struct Server {
  Echo echo;
  TcpFanout fanout;
  explicit Server(FanoutLimits limits = {}) : fanout("test", "127.0.0.1", 0, limits, echo) {
    echo.fanout = &fanout;
    fanout.start();
  }
};

TEST(TcpFanout, GreetsAndAnswersManyClients) {
  Server s;
  EXPECT_GT(s.fanout.port(), 0);
  std::vector<std::unique_ptr<test::Client>> clients;
  for (int i = 0; i < 20; ++i) clients.push_back(std::make_unique<test::Client>(s.fanout.port()));
  for (auto& c : clients) EXPECT_EQ(c->line(), "hello\r\n");
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(clients[i]->send("line " + std::to_string(i) + "\r\n"));
  for (int i = 0; i < 20; ++i) EXPECT_EQ(clients[i]->line(), "echo: line " + std::to_string(i) + "\r\n");
  const auto h = s.fanout.health();
  EXPECT_EQ(h.state, "listening");
  EXPECT_EQ(h.clients, 20u);
  EXPECT_EQ(h.connections, 20u);
  EXPECT_EQ(h.messages_sent, 40u);
  EXPECT_EQ(h.drops, 0u);
}

TEST(TcpFanout, AGpsdCommandNeedsNoNewline) {
  Server s;
  test::Client c(s.fanout.port());
  EXPECT_EQ(c.line(), "hello\r\n");
  ASSERT_TRUE(c.send("?WATCH={\"enable\":true};"));
  EXPECT_EQ(c.line(), "echo: ?WATCH={\"enable\":true};\r\n");
}

TEST(TcpFanout, AClientThatStopsReadingIsDroppedWhileAnotherKeepsReceiving) {
  FanoutLimits limits;
  limits.max_queue_bytes = 16 * 1024;
  limits.send_buffer_bytes = 4096;
  Server s(limits);
  test::Client stalled(s.fanout.port(), 4096);  // never reads
  test::Client reader(s.fanout.port());
  ASSERT_EQ(reader.line(), "hello\r\n");
  s.echo.burst = 1000;  // 50 kB/s to each
  const auto t0 = std::chrono::steady_clock::now();
  int received = 0;
  while (s.fanout.health().drops == 0 && std::chrono::steady_clock::now() - t0 < 20s) {
    if (reader.line(1s)) ++received;
  }
  EXPECT_EQ(s.fanout.health().drops, 1u);
  EXPECT_TRUE(stalled.closed_by_server(2s)) << "its connection is closed";
  // The reader was never held up: it keeps receiving at the full rate.
  const auto t1 = std::chrono::steady_clock::now();
  int after = 0;
  while (std::chrono::steady_clock::now() - t1 < 500ms) {
    if (reader.line(1s)) ++after;
  }
  EXPECT_GT(after, 10);
  EXPECT_GT(received, 10);
  EXPECT_EQ(s.fanout.health().clients, 1u);
}

TEST(TcpFanout, JunkAndOverLongLinesDoNotStopTheServer) {
  FanoutLimits limits;
  limits.max_line_bytes = 64;
  Server s(limits);
  test::Client junk(s.fanout.port());
  test::Client good(s.fanout.port());
  ASSERT_EQ(good.line(), "hello\r\n");
  std::string bytes;
  for (int i = 0; i < 200000; ++i) bytes += static_cast<char>((i * 7919) % 256 == '\n' ? 0 : (i * 7919) % 256);
  std::thread flood([&] {
    for (int i = 0; i < 20; ++i) junk.send(bytes);
  });
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(good.send("ping " + std::to_string(i) + "\n"));
    EXPECT_EQ(good.line(2s), "echo: ping " + std::to_string(i) + "\r\n");
  }
  flood.join();
  ASSERT_TRUE(good.send("still here\n"));
  EXPECT_EQ(good.line(2s), "echo: still here\r\n");
}

TEST(TcpFanout, PastMaxClientsANewOneIsClosedAtOnce) {
  FanoutLimits limits;
  limits.max_clients = 2;
  Server s(limits);
  test::Client a(s.fanout.port()), b(s.fanout.port());
  ASSERT_EQ(a.line(), "hello\r\n");
  ASSERT_EQ(b.line(), "hello\r\n");
  test::Client c(s.fanout.port());
  EXPECT_TRUE(c.closed_by_server(2s));
  EXPECT_EQ(s.fanout.health().refused, 1u);
  EXPECT_EQ(s.fanout.health().clients, 2u);
}

TEST(TcpFanout, ABusyAddressIsAnErrorNamingIt) {
  Server s;
  Echo other;
  try {
    TcpFanout second("gpsd_out", "127.0.0.1", s.fanout.port(), {}, other);
    FAIL() << "bound twice";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("gpsd_out: cannot listen on 127.0.0.1:" + std::to_string(s.fanout.port())),
              std::string::npos)
        << e.what();
  }
}

TEST(TcpFanout, StopClosesEveryClient) {
  Server s;
  test::Client a(s.fanout.port());
  ASSERT_EQ(a.line(), "hello\r\n");
  s.fanout.stop();
  EXPECT_TRUE(a.closed_by_server(2s));
  EXPECT_EQ(s.fanout.health().state, "stopped");
}

}  // namespace
}  // namespace plans::outputs
