// A plain TCP client for the API tests: raw bytes out, raw bytes in, no HTTP library, so a test
// can send half a request, garbage, or read a stream as it comes.
#pragma once

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <string>

namespace plans::api::test {

using Clock = std::chrono::steady_clock;

// A client socket connected to 127.0.0.1:port.
class Conn {
 public:
  explicit Conn(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      ADD_FAILURE() << "connect: " << std::strerror(errno);
    }
  }
  ~Conn() {
    if (fd_ >= 0) ::close(fd_);
  }
  Conn(const Conn&) = delete;
  Conn& operator=(const Conn&) = delete;
  int fd() const { return fd_; }
  int local_port() const {
    sockaddr_in a{};
    socklen_t len = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    return ntohs(a.sin_port);
  }
  bool send(const std::string& s) const {
    return ::send(fd_, s.data(), s.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(s.size());
  }
  // Reads until the server closes the connection, done(what was read) holds, or the timeout passes.
  template <typename Done>
  std::string read_until(std::chrono::milliseconds timeout, bool* closed, const Done& done) const {
    std::string out;
    const auto deadline = Clock::now() + timeout;
    if (closed) *closed = false;
    while (!done(out)) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      pollfd p{fd_, POLLIN, 0};
      if (left <= 0 || ::poll(&p, 1, static_cast<int>(left)) <= 0) return out;
      char buf[4096];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) {
        if (closed) *closed = true;
        return out;
      }
      out.append(buf, static_cast<std::size_t>(n));
    }
    return out;
  }
  // Everything until the server closes the connection (or the timeout passes: closed = false).
  std::string read_to_close(std::chrono::milliseconds timeout, bool* closed = nullptr) const {
    return read_until(timeout, closed, [](const std::string&) { return false; });
  }
  // One response with Content-Length framing (reads until its body is complete).
  std::string read_response(std::chrono::milliseconds timeout) const {
    return read_until(timeout, nullptr, [](const std::string& out) {
      const auto head_end = out.find("\r\n\r\n");
      const auto cl = out.find("Content-Length: ");
      return head_end != std::string::npos && cl != std::string::npos && cl < head_end &&
             out.size() >= head_end + 4 + std::stoul(out.substr(cl + 16));
    });
  }

 private:
  int fd_ = -1;
};

inline std::string status_line(const std::string& response) { return response.substr(0, response.find("\r\n")); }

}  // namespace plans::api::test
