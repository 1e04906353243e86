#include "outputs/tcp_fanout.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace plans::outputs {

namespace {

void nonblocking(int fd) { ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK); }

}  // namespace

TcpFanout::TcpFanout(std::string name, const std::string& host, std::uint16_t port, FanoutLimits limits,
                     FanoutHandler& handler)
    : name_(std::move(name)), limits_(limits), handler_(handler) {
  const std::string where = name_ + ": cannot listen on " +
                            (host.find(':') != std::string::npos ? "[" + host + "]" : host) + ":" +
                            std::to_string(port);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port);
  if (const int rc = ::getaddrinfo(host.c_str(), service.c_str(), &hints, &found); rc != 0) {
    throw std::runtime_error(where + ": " + ::gai_strerror(rc));
  }
  std::string why = "no address";
  for (addrinfo* a = found; a != nullptr; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    const int one = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);  // not SO_REUSEPORT: no silent sharing
    if (::bind(fd, a->ai_addr, a->ai_addrlen) == 0 && ::listen(fd, SOMAXCONN) == 0) {
      listen_fd_ = fd;
      break;
    }
    why = std::strerror(errno);
    ::close(fd);
  }
  ::freeaddrinfo(found);
  if (listen_fd_ < 0) throw std::runtime_error(where + ": " + why);
  nonblocking(listen_fd_);
  sockaddr_storage bound{};
  socklen_t len = sizeof bound;
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&bound), &len);
  port_ = bound.ss_family == AF_INET6 ? ntohs(reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port)
                                      : ntohs(reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
}

TcpFanout::~TcpFanout() {
  stop();
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

void TcpFanout::start() {
  running_ = true;
  thread_ = std::jthread([this](std::stop_token stop) { run(stop); });
}

void TcpFanout::stop() {
  if (thread_.joinable()) {
    thread_.request_stop();
    thread_.join();
  }
  for (auto& [id, c] : clients_) {
    if (c.fd >= 0) ::close(c.fd);
  }
  clients_.clear();
  client_count_ = 0;
  running_ = false;
}

void TcpFanout::send(ClientId id, std::string_view data, int messages) {
  const auto it = clients_.find(id);
  if (it == clients_.end() || it->second.close) return;
  Client& c = it->second;
  if (c.out.size() - c.out_offset + data.size() > limits_.max_queue_bytes) {
    c.close = true;  // it stopped reading: dropped, never waited for
    ++drops_;
    return;
  }
  if (c.out_offset > 0 && c.out_offset == c.out.size()) {
    c.out.clear();
    c.out_offset = 0;
  }
  c.out.append(data);
  messages_ += static_cast<std::uint64_t>(messages);
  write_client(c);
}

void TcpFanout::for_each_client(const std::function<void(ClientId)>& f) const {
  std::vector<ClientId> ids;
  for (const auto& [id, c] : clients_) {
    if (!c.close) ids.push_back(id);
  }
  for (const ClientId id : ids) f(id);
}

bus::OutputHealth TcpFanout::health() const {
  bus::OutputHealth h;
  h.state = running_ ? "listening" : "stopped";
  h.port = port_;
  h.clients = static_cast<std::uint64_t>(client_count_.load());
  h.connections = connections_;
  h.messages_sent = messages_;
  h.drops = drops_;
  h.refused = refused_;
  return h;
}

void TcpFanout::run(std::stop_token stop) {
  auto next_tick = std::chrono::steady_clock::now();
  std::vector<pollfd> fds;
  std::vector<ClientId> ids;
  while (!stop.stop_requested()) {
    fds.clear();
    ids.clear();
    fds.push_back({listen_fd_, POLLIN, 0});
    for (const auto& [id, c] : clients_) {
      short events = POLLIN;
      if (c.out_offset < c.out.size()) events |= POLLOUT;
      fds.push_back({c.fd, events, 0});
      ids.push_back(id);
    }
    const auto now = std::chrono::steady_clock::now();
    const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(next_tick - now).count();
    ::poll(fds.data(), fds.size(), static_cast<int>(std::max<long long>(0, wait)));
    if (fds[0].revents & POLLIN) accept_clients();
    for (std::size_t i = 1; i < fds.size(); ++i) {
      const auto it = clients_.find(ids[i - 1]);
      if (it == clients_.end()) continue;
      Client& c = it->second;
      if (fds[i].revents & (POLLERR | POLLNVAL)) c.close = true;
      if (!c.close && (fds[i].revents & (POLLIN | POLLHUP))) read_client(it->first, c);
      if (!c.close && (fds[i].revents & POLLOUT)) write_client(c);
    }
    if (std::chrono::steady_clock::now() >= next_tick) {
      next_tick = std::chrono::steady_clock::now() + limits_.tick;
      handler_.on_tick(std::chrono::steady_clock::now());
    }
    for (auto it = clients_.begin(); it != clients_.end();) {
      if (it->second.close) {
        close_client(it->first, it->second);
        it = clients_.erase(it);
      } else {
        ++it;
      }
    }
    client_count_ = static_cast<int>(clients_.size());
  }
}

void TcpFanout::accept_clients() {
  for (;;) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;  // EAGAIN: no more; anything else: try again next round
    if (static_cast<int>(clients_.size()) >= limits_.max_clients) {
      ++refused_;  // counted before the client can see the close
      ::close(fd);
      continue;
    }
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    ::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &limits_.send_buffer_bytes, sizeof limits_.send_buffer_bytes);
    const ClientId id = next_id_++;
    clients_[id].fd = fd;
    ++connections_;
    client_count_ = static_cast<int>(clients_.size());
    handler_.on_connect(id);
  }
}

void TcpFanout::read_client(ClientId id, Client& c) {
  char buf[4096];
  std::size_t taken = 0;
  while (taken < limits_.read_slice_bytes && !c.close) {
    const ssize_t n = ::recv(c.fd, buf, sizeof buf, 0);
    if (n == 0) {
      c.close = true;  // the client went away
      return;
    }
    if (n < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) c.close = true;
      return;
    }
    taken += static_cast<std::size_t>(n);
    for (ssize_t i = 0; i < n && !c.close; ++i) {
      const char ch = buf[i];
      if (ch == '\n') {
        if (!c.discarding) {
          if (!c.in.empty() && c.in.back() == '\r') c.in.pop_back();
          if (!c.in.empty()) handler_.on_line(id, c.in);
        }
        c.in.clear();
        c.discarding = false;
        c.braces = 0;
        continue;
      }
      if (c.discarding) continue;
      if (c.in.size() >= limits_.max_line_bytes) {
        c.discarding = true;  // an over-long line: dropped to its end
        c.in.clear();
        continue;
      }
      c.in += ch;
      if (ch == '{') ++c.braces;
      if (ch == '}') --c.braces;
      // gpsd's clients end a command with ';' and often no newline ("?WATCH={...};"): a request
      // is complete at a ';' outside its JSON argument.
      if (ch == ';' && c.in.front() == '?' && c.braces <= 0) {
        handler_.on_line(id, c.in);
        c.in.clear();
        c.braces = 0;
      }
    }
  }
}

void TcpFanout::write_client(Client& c) {
  while (c.out_offset < c.out.size()) {
    const ssize_t n = ::send(c.fd, c.out.data() + c.out_offset, c.out.size() - c.out_offset, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) c.close = true;
      return;
    }
    c.out_offset += static_cast<std::size_t>(n);
  }
  c.out.clear();
  c.out_offset = 0;
}

void TcpFanout::close_client(ClientId id, Client& c) {
  handler_.on_close(id);
  ::close(c.fd);
  c.fd = -1;
}

}  // namespace plans::outputs
