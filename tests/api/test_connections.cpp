// The API's connection model on a real server on 127.0.0.1 with real sockets: TCP_NODELAY on the
// sockets the server accepted, clients that never finish their request (or dribble it) closed at
// the request deadline without starving others, garbage answered 400 and closed, and a bound on
// connections past which a new one gets a 503 at once.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "api/server.hpp"
#include "tests/api/fixtures.hpp"
#include "tests/api/socket_client.hpp"

namespace plans::api {
namespace {

using namespace std::chrono_literals;
using test::Clock;
using test::Conn;
using test::status_line;

constexpr const char* kGetHealth = "GET /api/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";

class Connections : public ::testing::Test {
 protected:
  void start(ApiConfig config) {
    config.host = "127.0.0.1";
    config.port = 0;
    server = std::make_unique<ApiServer>(config, publisher, nullptr);
    publisher.publish(std::make_shared<const bus::Snapshot>(test::sample_snapshot(65.0, 25.0)));
    server->start();
  }
  void start_with_request_timeout(std::chrono::milliseconds t) {
    ApiConfig config;
    config.connections.request_timeout = t;
    start(config);
  }
  // A new connection that has sent these bytes.
  std::unique_ptr<Conn> sent(const std::string& bytes) const {
    auto c = std::make_unique<Conn>(server->port());
    EXPECT_TRUE(c->send(bytes));
    return c;
  }
  // A fresh connection's GET /health: its status line and how long the answer took.
  std::pair<std::string, std::chrono::milliseconds> fresh_health(std::chrono::milliseconds timeout = 5000ms) const {
    const auto t0 = Clock::now();
    Conn c(server->port());
    c.send(kGetHealth);
    const std::string r = c.read_response(timeout);
    return {status_line(r), std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - t0)};
  }

  bus::SnapshotPublisher publisher;
  std::unique_ptr<ApiServer> server;
};

// The socket the server accepted for a client is in this process: find it by its peer's port.
TEST_F(Connections, AcceptedSocketsHaveTcpNoDelay) {
  start({});
  Conn c(server->port());
  ASSERT_TRUE(c.send(kGetHealth));
  ASSERT_EQ(status_line(c.read_response(5000ms)), "HTTP/1.1 200 OK");
  int found = 0;
  for (int fd = 3; fd < 4096; ++fd) {
    sockaddr_in local{}, peer{};
    socklen_t ll = sizeof local, pl = sizeof peer;
    if (::getsockname(fd, reinterpret_cast<sockaddr*>(&local), &ll) != 0 || local.sin_family != AF_INET) continue;
    if (::getpeername(fd, reinterpret_cast<sockaddr*>(&peer), &pl) != 0) continue;
    if (ntohs(local.sin_port) != server->port() || ntohs(peer.sin_port) != c.local_port()) continue;
    int nodelay = 0;
    socklen_t len = sizeof nodelay;
    ASSERT_EQ(::getsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &nodelay, &len), 0);
    EXPECT_NE(nodelay, 0) << "the server's socket for this connection has Nagle's algorithm on";
    ++found;
  }
  EXPECT_EQ(found, 1);
}

// Many requests on one keep-alive connection, each answered on the same socket.
TEST_F(Connections, KeepAliveServesManyRequests) {
  start({});
  Conn c(server->port());
  for (int i = 0; i < 200; ++i) {
    ASSERT_TRUE(c.send(kGetHealth));
    const std::string r = c.read_response(5000ms);
    ASSERT_EQ(status_line(r), "HTTP/1.1 200 OK") << "request " << i;
    ASSERT_EQ(r.find("Connection: close"), std::string::npos) << "request " << i;
  }
}

TEST_F(Connections, StuckHalfRequestsDoNotStarveOthers) {
  start({});  // default request timeout (2 s): the stuck clients stay stuck during the check
  std::vector<std::unique_ptr<Conn>> stuck;
  for (int i = 0; i < 64; ++i) {
    stuck.push_back(sent("GET /api/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n"));
  }
  std::this_thread::sleep_for(100ms);
  for (int i = 0; i < 5; ++i) {
    const auto [status, took] = fresh_health();
    EXPECT_EQ(status, "HTTP/1.1 200 OK");
    EXPECT_LT(took, 1000ms) << "a new request waited behind " << stuck.size() << " stuck clients";
  }
}

TEST_F(Connections, IncompleteRequestClosedAtTheDeadline) {
  start_with_request_timeout(300ms);
  // The request line and one header, never the blank line: a 400 once the deadline passes, then EOF.
  const auto t0 = Clock::now();
  const auto half = sent("GET /api/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n");
  bool closed = false;
  const std::string r = half->read_to_close(5000ms, &closed);
  const auto took = Clock::now() - t0;
  EXPECT_TRUE(closed);
  EXPECT_EQ(status_line(r), "HTTP/1.1 400 Bad Request");
  EXPECT_GE(took, 250ms);
  EXPECT_LT(took, 1500ms);
  // Half a request line: closed without an answer.
  EXPECT_EQ(sent("GET /api/v1/hea")->read_to_close(5000ms, &closed), "");
  EXPECT_TRUE(closed);
}

// The deadline is for the whole head, not for each read: a byte every 50 ms does not keep it open.
TEST_F(Connections, DribblingClientClosedAtTheDeadline) {
  start_with_request_timeout(300ms);
  const auto t0 = Clock::now();
  const auto c = sent("GET /api/v1/health HTTP/1.1\r\n");
  bool closed = false;
  for (int i = 0; i < 60 && !closed; ++i) {
    if (!c->send("X")) break;  // the server closed it
    pollfd p{c->fd(), POLLIN, 0};
    if (::poll(&p, 1, 50) > 0) {
      c->read_to_close(2000ms, &closed);
    }
  }
  EXPECT_TRUE(closed);
  EXPECT_LT(Clock::now() - t0, 1500ms);
}

TEST_F(Connections, GarbageGets400AndTheServerStaysResponsive) {
  start({});
  for (int i = 0; i < 300; ++i) {
    Conn c(server->port());
    ASSERT_TRUE(c.send(i % 2 ? "\x16\x03\x01garbage\r\n\r\n" : "HELLO THERE\r\n\r\n"));
    bool closed = false;
    const std::string r = c.read_to_close(5000ms, &closed);
    ASSERT_EQ(status_line(r), "HTTP/1.1 400 Bad Request") << "request " << i;
    ASSERT_NE(r.find("{\"error\":"), std::string::npos);
    ASSERT_TRUE(closed) << "request " << i;
  }
  const auto [status, took] = fresh_health();
  EXPECT_EQ(status, "HTTP/1.1 200 OK");
  EXPECT_LT(took, 1000ms);
}

TEST_F(Connections, PastTheBoundANewConnectionGets503AtOnce) {
  ApiConfig config;
  config.connections.max_connections = 4;
  start(config);
  std::vector<std::unique_ptr<Conn>> idle;
  for (int i = 0; i < 4; ++i) {
    idle.push_back(std::make_unique<Conn>(server->port()));
    ASSERT_TRUE(idle.back()->send(kGetHealth));
    ASSERT_EQ(status_line(idle.back()->read_response(5000ms)), "HTTP/1.1 200 OK");  // kept alive, idle
  }
  const auto t0 = Clock::now();
  Conn extra(server->port());
  bool closed = false;
  const std::string r = extra.read_to_close(5000ms, &closed);
  EXPECT_LT(Clock::now() - t0, 500ms);
  EXPECT_EQ(status_line(r), "HTTP/1.1 503 Service Unavailable");
  EXPECT_NE(r.find("too many connections"), std::string::npos);
  EXPECT_TRUE(closed);
  idle.clear();  // closing them frees their workers
  std::this_thread::sleep_for(300ms);
  const auto [status, took] = fresh_health();
  EXPECT_EQ(status, "HTTP/1.1 200 OK");
}

TEST_F(Connections, StopEndsIdleKeepAliveConnectionsPromptly) {
  start({});
  Conn c(server->port());
  ASSERT_TRUE(c.send(kGetHealth));
  ASSERT_EQ(status_line(c.read_response(5000ms)), "HTTP/1.1 200 OK");
  const auto t0 = Clock::now();
  server->stop();
  EXPECT_LT(Clock::now() - t0, 1000ms);  // not the 5 s keep-alive timeout
}

}  // namespace
}  // namespace plans::api
