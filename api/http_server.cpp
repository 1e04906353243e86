#include "api/http_server.hpp"

#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string_view>

namespace plans::api {

namespace {

using Clock = std::chrono::steady_clock;

thread_local bool tl_refusing = false;    // set by the pool while it runs a task it has no thread for
thread_local bool tl_close_after = false;  // set by the error handler for httplib's own 4xx

int remaining_ms(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return static_cast<int>(std::clamp<long long>(left, 0, 1000000));
}

// Waits for events on fd until the deadline, in slices so that a stopping server is noticed.
// True when an event came.
template <typename Stop>
bool wait_for(int fd, short events, Clock::time_point deadline, const Stop& stop) {
  for (;;) {
    if (stop()) return false;
    const int ms = std::min(remaining_ms(deadline), 100);
    pollfd p{fd, events, 0};
    const int r = ::poll(&p, 1, ms);
    if (r > 0) return true;
    if (r < 0 && errno != EINTR) return false;
    if (r == 0 && Clock::now() >= deadline) return false;
  }
}

void ip_and_port(const sockaddr_storage& addr, socklen_t len, std::string& ip, int& port) {
  char host[NI_MAXHOST], serv[NI_MAXSERV];
  if (::getnameinfo(reinterpret_cast<const sockaddr*>(&addr), len, host, sizeof host, serv, sizeof serv,
                    NI_NUMERICHOST | NI_NUMERICSERV) == 0) {
    ip = host;
    port = std::atoi(serv);
  }
}

// A connected socket as httplib's Stream: buffered reads that fail once the request's total
// deadline has passed, and writes that wait at most write_timeout for room.
class ConnStream final : public httplib::Stream {
 public:
  ConnStream(int fd, const HttpServer& server) : fd_(fd), server_(server) {}

  void set_deadline(Clock::time_point d) { deadline_ = d; }
  bool buffered() const { return pos_ < end_; }
  bool deadline_passed() const { return Clock::now() >= deadline_; }

  bool is_readable() const override {
    return buffered() || wait_for(fd_, POLLIN, deadline_, [this] { return server_.stopping(); });
  }
  bool is_writable() const override {
    return !server_.stopping() &&
           wait_for(fd_, POLLOUT, Clock::now() + server_.limits().write_timeout, [this] { return server_.stopping(); });
  }
  ssize_t read(char* ptr, std::size_t size) override {
    if (!buffered()) {
      if (!is_readable()) return -1;
      const ssize_t n = ::recv(fd_, buf_, sizeof buf_, 0);
      if (n <= 0) return n;
      pos_ = 0;
      end_ = static_cast<std::size_t>(n);
    }
    const std::size_t n = std::min(size, end_ - pos_);
    std::memcpy(ptr, buf_ + pos_, n);
    pos_ += n;
    return static_cast<ssize_t>(n);
  }
  ssize_t write(const char* ptr, std::size_t size) override {
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = ::send(fd_, ptr + done, size - done, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n > 0) {
        done += static_cast<std::size_t>(n);
      } else if (n < 0 && errno == EINTR) {
        continue;
      } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
        if (!is_writable()) return -1;
      } else {
        return -1;
      }
    }
    return static_cast<ssize_t>(size);
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    if (::getpeername(fd_, reinterpret_cast<sockaddr*>(&a), &len) == 0) ip_and_port(a, len, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) == 0) ip_and_port(a, len, ip, port);
  }
  socket_t socket() const override { return fd_; }

 private:
  int fd_;
  const HttpServer& server_;
  Clock::time_point deadline_ = Clock::now();
  char buf_[4096];
  std::size_t pos_ = 0, end_ = 0;
};

}  // namespace

ConnectionPool::ConnectionPool(std::size_t max_threads, std::function<void(std::function<void()>)> refuse)
    : max_threads_(std::max<std::size_t>(1, max_threads)), refuse_(std::move(refuse)) {}

ConnectionPool::~ConnectionPool() { shutdown(); }

void ConnectionPool::enqueue(std::function<void()> fn) {
  {
    std::unique_lock lock(mutex_);
    if (jobs_.size() < idle_) {
      jobs_.push_back(std::move(fn));
      cv_.notify_one();
      return;
    }
    if (threads_.size() < max_threads_) {
      jobs_.push_back(std::move(fn));
      threads_.emplace_back([this] { work(); });
      return;
    }
  }
  refuse_(std::move(fn));
}

void ConnectionPool::work() {
  std::unique_lock lock(mutex_);
  for (;;) {
    ++idle_;
    cv_.wait(lock, [this] { return !jobs_.empty() || shutdown_; });
    --idle_;
    if (jobs_.empty()) return;  // shut down with nothing left to run
    auto fn = std::move(jobs_.front());
    jobs_.pop_front();
    lock.unlock();
    fn();
    lock.lock();
  }
}

void ConnectionPool::shutdown() {
  std::vector<std::thread> threads;
  {
    std::lock_guard lock(mutex_);
    shutdown_ = true;
    threads.swap(threads_);
  }
  cv_.notify_all();
  for (auto& t : threads) t.join();
}

HttpServer::HttpServer(const ConnectionLimits& limits) : limits_(limits) {
  set_tcp_nodelay(true);
  set_keep_alive_max_count(static_cast<std::size_t>(std::max(1, limits.keep_alive_max_requests)));
  set_keep_alive_timeout(std::max<time_t>(1, std::chrono::duration_cast<std::chrono::seconds>(limits.keep_alive_timeout).count()));
  new_task_queue = [this] {
    return new ConnectionPool(static_cast<std::size_t>(std::max(1, limits_.max_connections)),
                              [](std::function<void()> fn) {
                                tl_refusing = true;
                                fn();  // process_and_close_socket sees tl_refusing and refuses
                                tl_refusing = false;
                              });
  };
}

void HttpServer::widen_backlog() {
  if (svr_sock_ != INVALID_SOCKET) ::listen(svr_sock_, SOMAXCONN);
}

void HttpServer::close_after_this_request() { tl_close_after = true; }

void HttpServer::refuse(socket_t sock) {
  ++counters_.refused;
  static constexpr std::string_view kBusy =
      "HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/json\r\nContent-Length: 59\r\n"
      "Connection: close\r\nRetry-After: 1\r\n\r\n"
      "{\"error\":\"too many connections open to the API; try again\"}";
  static_assert(kBusy.size() - kBusy.find("\r\n\r\n") - 4 == 59);
  // Never blocks the accepting thread: what does not fit in the socket's buffer is dropped.
  (void)::send(sock, kBusy.data(), kBusy.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
  ::shutdown(sock, SHUT_WR);
  ::close(sock);
}

bool HttpServer::process_and_close_socket(socket_t sock) {
  if (tl_refusing) {
    refuse(sock);
    return false;
  }
  ++counters_.accepted;
  ++counters_.open;
  const int yes = 1;
  ::setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  ConnStream strm(sock, *this);
  bool ok = true;
  const auto stop = [this] { return stopping(); };
  for (int left = std::max(1, limits_.keep_alive_max_requests); left > 0 && !stopping(); --left) {
    // Idle between requests: wait for the next one's first byte, at most keep_alive_timeout.
    if (!strm.buffered() && !wait_for(sock, POLLIN, Clock::now() + limits_.keep_alive_timeout, stop)) break;
    strm.set_deadline(Clock::now() + limits_.request_timeout);
    tl_close_after = false;
    bool closed = false;
    ok = process_request(strm, left == 1, closed, nullptr);
    if ((!ok || tl_close_after) && strm.deadline_passed()) ++counters_.timed_out;
    if (!ok || closed || tl_close_after) break;
  }
  tl_close_after = false;
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
  --counters_.open;
  return ok;
}

}  // namespace plans::api
