// cpp-httplib with the API's connection model (api/README.md, "Connections"). httplib's own
// connection handling reads with a per-read timeout (a client that dribbles a byte a second holds
// its worker forever), keeps a connection open after a request it could not parse, sends without
// TCP_NODELAY, listens with a backlog of 5 and queues connections behind a fixed pool of 8
// workers. Its request parser, router and response writer are fine, so this keeps them and
// replaces only the connection loop around them (the virtual process_and_close_socket) and the
// task queue that runs it. Internal to api/: server.cpp and the tests include it.
#pragma once

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "api/limits.hpp"

namespace plans::api {

// Counters of the connection layer (read by /metrics; all monotonic except open).
struct ConnectionCounters {
  std::atomic<long long> accepted{0};   // connections handed to a worker
  std::atomic<long long> refused{0};    // answered 503 at once: max_connections were open
  std::atomic<long long> timed_out{0};  // closed because a request did not arrive in time
  std::atomic<int> open{0};             // connections being served now
};

// The task queue httplib hands each accepted socket to: a thread per connection, created on
// demand up to max_threads and reused afterwards. When every thread is busy the connection is
// refused on the accepting thread (a short non-blocking write of a 503), never queued.
class ConnectionPool final : public httplib::TaskQueue {
 public:
  // refuse(fn) runs a task the pool has no thread for, on the caller's thread.
  ConnectionPool(std::size_t max_threads, std::function<void(std::function<void()>)> refuse);
  ~ConnectionPool() override;
  void enqueue(std::function<void()> fn) override;
  void shutdown() override;  // runs the queued tasks to their end and joins every thread

 private:
  void work();
  const std::size_t max_threads_;
  const std::function<void(std::function<void()>)> refuse_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> jobs_;
  std::vector<std::thread> threads_;
  std::size_t idle_ = 0;
  bool shutdown_ = false;
};

class HttpServer final : public httplib::Server {
 public:
  explicit HttpServer(const ConnectionLimits& limits);
  // After bind_to_port: replaces httplib's listen backlog of 5 with the kernel's maximum, so a
  // burst of connections waits in the kernel for the accepting thread instead of being reset.
  void widen_backlog();
  // Asks the connection loops (and long answers such as the stream) to end; stop() does it too.
  void begin_stop() { stopping_ = true; }
  bool stopping() const { return stopping_ || svr_sock_ == INVALID_SOCKET; }
  // Marks the connection of the request being answered on this thread to be closed after the
  // answer (a request httplib could not parse leaves the stream at an unknown place).
  static void close_after_this_request();
  const ConnectionLimits& limits() const { return limits_; }
  const ConnectionCounters& counters() const { return counters_; }

 private:
  bool process_and_close_socket(socket_t sock) override;
  void refuse(socket_t sock);
  const ConnectionLimits limits_;
  ConnectionCounters counters_;
  std::atomic<bool> stopping_{false};
};

}  // namespace plans::api
