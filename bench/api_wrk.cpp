// The API's latency and connection model, timed (issue 14, item 1). Not a google-benchmark
// program: it serves the API and measures it from outside with wrk and raw sockets.
//
//   api_wrk [--port P] [--external] [--hours H] [--seconds S]
//
// Without --external it records a session with the simulator (gnss-windows-gc-65n, H hours,
// default 1), runs it through the daemon's replay path (decoders, reorder stage, filter) paced to
// the recording's own clock (so the filter works at the full sensor rate, as live) publishing
// every snapshot to an ApiServer on 127.0.0.1:P, and measures that server. With --external it
// measures a plansd already listening on 127.0.0.1:P (for before/after comparisons). Measures:
//  1. wrk -t1 -c1 -d3s --latency /api/v1/health (one keep-alive connection: the Nagle stall),
//  2. wrk -t2 -c4 -dS --latency /api/v1/position (4 keep-alive connections, as fast as wrk goes),
//     and the same at a fixed 1 000 requests/s (a client of its own: Debian's wrk has no fixed rate),
//  3. a new GET /api/v1/health while 8, 16 and 500 connections hold a half-sent request,
//  4. 16 stream clients, 250 idle and 250 dribbling connections, and new clients' GET /api/v1/position,
//  5. 2000 malformed requests in a row, then a new GET /api/v1/health.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "api/server.hpp"
#include "daemon/core/replay.hpp"
#include "sim/record.hpp"

namespace {

using namespace plans;
using Clock = std::chrono::steady_clock;

int connect_to(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// Sends the request and waits for the first bytes of an answer: the status code, or 0 if none
// came within the timeout (or the connection was closed without one).
int status_within(int fd, const std::string& request, int timeout_ms) {
  if (fd < 0) return 0;
  if (::send(fd, request.data(), request.size(), MSG_NOSIGNAL) < 0) return 0;
  std::string got;
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  while (got.size() < 12) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    pollfd p{fd, POLLIN, 0};
    if (left <= 0 || ::poll(&p, 1, static_cast<int>(left)) <= 0) return 0;
    char buf[4096];
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) return 0;
    got.append(buf, static_cast<std::size_t>(n));
  }
  return std::atoi(got.c_str() + 9);
}

constexpr const char* kHealth = "GET /api/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";

// A new connection's GET /health: milliseconds until its status line, or -1 after 10 s.
double fresh_health_ms(int port) {
  const auto t0 = Clock::now();
  const int fd = connect_to(port);
  const int status = status_within(fd, kHealth, 10000);
  if (fd >= 0) ::close(fd);
  if (status != 200) return -1;
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

void run(const std::string& command) {
  std::printf("\n$ %s\n", command.c_str());
  std::fflush(stdout);
  if (std::system(command.c_str()) != 0) std::printf("(wrk failed)\n");
}

// Fixed-rate load (what wrk2 does and Debian's wrk cannot): `connections` keep-alive connections,
// each sending GET /api/v1/position on a fixed schedule, rate requests/s in all. Latency runs from
// the moment a request was due (not when it was sent), so a stall also counts against the requests
// it delayed.
void fixed_rate(int port, int connections, int rate, int seconds) {
  const auto period = std::chrono::nanoseconds(1000000000LL * connections / rate);
  const auto start = Clock::now() + std::chrono::milliseconds(100);
  const auto end = start + std::chrono::seconds(seconds);
  std::vector<std::vector<double>> lat(static_cast<std::size_t>(connections)), service(lat.size());
  std::atomic<int> failures{0};
  {
    std::vector<std::jthread> threads;
    for (int c = 0; c < connections; ++c) {
      threads.emplace_back([&, c] {
        // The client's own timer slack (50 us by default) would be counted as the server's lateness.
        ::prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
        const int fd = connect_to(port);
        const std::string req = "GET /api/v1/position HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
        auto due = start + period * c / connections;
        std::string buf;
        while (due < end && fd >= 0) {
          std::this_thread::sleep_until(due);
          const auto sent = Clock::now();
          if (::send(fd, req.data(), req.size(), MSG_NOSIGNAL) < 0) break;
          buf.clear();
          bool complete = false;
          while (!complete) {
            char chunk[8192];
            const ssize_t n = ::recv(fd, chunk, sizeof chunk, 0);
            if (n <= 0) break;
            buf.append(chunk, static_cast<std::size_t>(n));
            const auto head = buf.find("\r\n\r\n");
            const auto cl = buf.find("Content-Length: ");
            complete = head != std::string::npos && cl < head &&
                       buf.size() >= head + 4 + std::stoul(buf.substr(cl + 16));
          }
          if (!complete || buf.compare(0, 12, "HTTP/1.1 200") != 0) {
            ++failures;
            break;
          }
          const auto answered = Clock::now();
          lat[static_cast<std::size_t>(c)].push_back(std::chrono::duration<double, std::micro>(answered - due).count());
          service[static_cast<std::size_t>(c)].push_back(std::chrono::duration<double, std::micro>(answered - sent).count());
          due += period;
        }
        if (fd >= 0) ::close(fd);
      });
    }
  }
  const auto sorted = [](const std::vector<std::vector<double>>& per) {
    std::vector<double> all;
    for (const auto& l : per) all.insert(all.end(), l.begin(), l.end());
    std::sort(all.begin(), all.end());
    return all;
  };
  const std::vector<double> all = sorted(lat), sent = sorted(service);
  const auto at = [](const std::vector<double>& v, double f) {
    return v.empty() ? 0.0 : v[std::min(v.size() - 1, static_cast<std::size_t>(f * static_cast<double>(v.size())))];
  };
  const auto q = [&](double f) { return at(all, f); };
  std::printf("\nfixed rate: %d requests/s of GET /api/v1/position over %d keep-alive connections for %d s: "
              "%zu answered, %d failed\n  latency from the due time: p50 %.0f us, p90 %.0f us, p99 %.0f us, "
              "p99.9 %.0f us, max %.0f us\n", rate, connections, seconds, all.size(), failures.load(), q(0.5), q(0.9),
              q(0.99), q(0.999), all.empty() ? 0.0 : all.back());
  std::printf("  from the send to the whole answer: p50 %.0f us, p90 %.0f us, p99 %.0f us, p99.9 %.0f us\n",
              at(sent, 0.5), at(sent, 0.9), at(sent, 0.99), at(sent, 0.999));
}

void stuck_clients(int port, int n) {
  std::vector<int> fds;
  for (int i = 0; i < n; ++i) {
    const int fd = connect_to(port);
    if (fd < 0) break;
    (void)::send(fd, "GET /api/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n", 45, MSG_NOSIGNAL);
    fds.push_back(fd);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const double ms = fresh_health_ms(port);
  std::printf("%4d connections holding a half-sent request (%zu opened): a new GET /health ", n, fds.size());
  if (ms < 0) std::printf("got no answer in 10 s\n");
  else std::printf("answered in %.2f ms\n", ms);
  for (const int fd : fds) ::close(fd);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
}

// The connection model's target (issue 14, item 1): 16 stream clients reading, 250 idle
// keep-alive connections that sent nothing and 250 dribbling a request a byte at a time, while new
// clients ask GET /api/v1/position: each new client's time to its status line (20 of them, 50 ms
// apart, inside the 2 s the dribblers have before their deadline closes them).
void stream_idle_dribble(int port) {
  std::atomic<bool> done{false};
  std::atomic<long long> frames{0};
  std::vector<std::jthread> readers;
  for (int i = 0; i < 16; ++i) {
    readers.emplace_back([&, fd = connect_to(port)] {
      if (fd < 0) return;
      const std::string req = "GET /api/v1/stream HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
      (void)::send(fd, req.data(), req.size(), MSG_NOSIGNAL);
      char buf[8192];
      while (!done) {
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, 100) <= 0) continue;
        const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
        if (n <= 0) break;
        for (ssize_t k = 0; k + 6 < n; ++k) frames += std::memcmp(buf + k, "event:", 6) == 0;
      }
      ::close(fd);
    });
  }
  std::vector<int> idle, dribbling;
  for (int i = 0; i < 250; ++i) idle.push_back(connect_to(port));
  for (int i = 0; i < 250; ++i) dribbling.push_back(connect_to(port));
  const std::string request = "GET /api/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n";
  std::jthread dribbler([&] {
    for (std::size_t k = 0; k < request.size() && !done; ++k) {
      for (const int fd : dribbling) {
        if (fd >= 0) (void)::send(fd, request.data() + k, 1, MSG_NOSIGNAL | MSG_DONTWAIT);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::string position = "GET /api/v1/position HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
  std::vector<double> ms;
  int failed = 0;
  for (int i = 0; i < 20; ++i) {
    const auto t0 = Clock::now();
    const int fd = connect_to(port);
    const int status = status_within(fd, position, 10000);
    if (fd >= 0) ::close(fd);
    if (status == 200) ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    else ++failed;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  done = true;
  dribbler = {};
  readers.clear();
  for (const int fd : idle) if (fd >= 0) ::close(fd);
  for (const int fd : dribbling) if (fd >= 0) ::close(fd);
  std::sort(ms.begin(), ms.end());
  std::printf("16 stream clients (%lld frames read) + 250 idle + 250 dribbling connections: %zu new GET /position "
              "answered (%d not), median %.2f ms, max %.2f ms\n", frames.load(), ms.size(), failed,
              ms.empty() ? 0.0 : ms[ms.size() / 2], ms.empty() ? 0.0 : ms.back());
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
}

void malformed(int port, int n) {
  int answered = 0;
  const auto t0 = Clock::now();
  for (int i = 0; i < n; ++i) {
    const int fd = connect_to(port);
    if (status_within(fd, "THIS IS NOT HTTP\r\n\r\n", 2000) == 400) ++answered;
    if (fd >= 0) ::close(fd);
  }
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  const double ms = fresh_health_ms(port);
  std::printf("%d malformed requests in a row: %d answered 400 (within 2 s each), %.2f s in all; then a new "
              "GET /health %s%.2f ms\n", n, answered, s, ms < 0 ? "got no answer in 10 s " : "answered in ",
              ms < 0 ? 0.0 : ms);
}

}  // namespace

int main(int argc, char** argv) {
  int port = 0, seconds = 10;
  double hours = 1.0;
  bool external = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--port" && i + 1 < argc) port = std::atoi(argv[++i]);
    else if (a == "--hours" && i + 1 < argc) hours = std::atof(argv[++i]);
    else if (a == "--seconds" && i + 1 < argc) seconds = std::atoi(argv[++i]);
    else if (a == "--external") external = true;
    else {
      std::fprintf(stderr, "usage: api_wrk [--port P] [--external] [--hours H] [--seconds S]\n");
      return 2;
    }
  }
  if (external && port == 0) {
    std::fprintf(stderr, "api_wrk: --external needs --port\n");
    return 2;
  }

  bus::SnapshotPublisher publisher;
  std::unique_ptr<api::ApiServer> server;
  std::jthread feed;
  std::atomic<bool> stop{false};
  std::atomic<long long> snapshots{0};
  const auto dir = std::filesystem::temp_directory_path() / ("plans-api-wrk-" + std::to_string(::getpid()));
  std::unique_ptr<sim::Environment> env;
  if (!external) {
    const auto s = *sim::find_scenario("gnss-windows-gc-65n");
    env = std::make_unique<sim::Environment>(sim::Environment::load(s));
    std::printf("recording %.1f h of %s in %s ...\n", hours, s.name.c_str(), dir.c_str());
    std::fflush(stdout);
    const auto rec = sim::record_session(s, sim::sensor_model(s), *env, {dir, hours, 1});
    std::printf("recorded %.1f MB\n", static_cast<double>(rec.counts.bytes) / 1e6);
    server = std::make_unique<api::ApiServer>(api::ApiConfig{"127.0.0.1", port}, publisher, nullptr);
    server->start();
    port = server->port();
    daemon::ReplayOptions o;
    o.dir = dir;
    o.core.start = geodesy::Position{s.lat_deg * geodesy::deg, s.lon_deg * geodesy::deg, 0};
    o.model = &env->model;
    o.map = &env->map;
    // Paced to the recording's clock: each snapshot is published when its moment comes.
    auto first = std::make_shared<double>(-1);
    const auto wall0 = std::make_shared<Clock::time_point>();
    o.on_snapshot = [&, first, wall0](std::shared_ptr<const bus::Snapshot> snap) {
      if (stop) throw std::runtime_error("stopped");
      if (*first < 0) {
        *first = snap->bus_time_s;
        *wall0 = Clock::now();
      }
      std::this_thread::sleep_until(*wall0 + std::chrono::duration_cast<Clock::duration>(
                                                 std::chrono::duration<double>(snap->bus_time_s - *first)));
      publisher.publish(std::move(snap));
      ++snapshots;
    };
    feed = std::jthread([o] {
      try {
        daemon::replay(o);
      } catch (const std::exception&) {
      }
    });
    while (!publisher.latest() || !publisher.latest()->initialised) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    std::this_thread::sleep_for(std::chrono::seconds(2));
    std::printf("filter running, paced: %lld snapshots published in the first ~2 s\n", snapshots.load());
  }
  const std::string url = "http://127.0.0.1:" + std::to_string(port);
  const long long before = snapshots;
  const auto t0 = Clock::now();
  run("wrk -t1 -c1 -d3s --latency " + url + "/api/v1/health");
  run("wrk -t2 -c4 -d" + std::to_string(seconds) + "s --latency " + url + "/api/v1/position");
  fixed_rate(port, 4, 1000, seconds);
  if (!external) {
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("(the filter published %.0f snapshots/s meanwhile)\n", static_cast<double>(snapshots - before) / s);
  }
  std::printf("\n");
  for (const int n : {8, 16, 500}) stuck_clients(port, n);
  stream_idle_dribble(port);
  malformed(port, 2000);
  stop = true;
  if (server) server->stop();
  feed = {};
  std::filesystem::remove_all(dir);
  return 0;
}
