// A pseudo-terminal standing in for the receiver's serial port in the system tests.
#pragma once

#include <pty.h>

#include <cerrno>
#include <cstring>

#include "tests/system/plansd_process.hpp"

namespace plans::system_test {

// A pty whose slave is reachable through a symlink (as /dev/serial/by-id is).
struct Pty {
  int master = -1, slave = -1;
  std::string slave_path;
  Pty() {
    char name[256];
    if (::openpty(&master, &slave, name, nullptr, nullptr) != 0) throw std::runtime_error("openpty");
    slave_path = name;
    ::fcntl(master, F_SETFL, O_NONBLOCK);
    // Not inherited by plansd: a master left open in the child would keep the pty from hanging up.
    ::fcntl(master, F_SETFD, FD_CLOEXEC);
    ::fcntl(slave, F_SETFD, FD_CLOEXEC);
  }
  ~Pty() { close(); }
  void close() {
    if (master >= 0) ::close(master);
    if (slave >= 0) ::close(slave);
    master = slave = -1;
  }
  // All of it: a burst is larger than the pty's buffer, so wait for room as a serial line would.
  void write(const std::string& s) const {
    std::size_t done = 0;
    while (done < s.size()) {
      const ssize_t n = ::write(master, s.data() + done, s.size() - done);
      if (n > 0) {
        done += static_cast<std::size_t>(n);
        continue;
      }
      pollfd p{master, POLLOUT, 0};
      if (::poll(&p, 1, 5000) <= 0) {
        ADD_FAILURE() << "pty write stuck after " << done << " of " << s.size() << " bytes: " << std::strerror(errno);
        return;
      }
    }
  }
  std::string read_available() const {
    std::string out;
    char buf[4096];
    ssize_t n;
    while ((n = ::read(master, buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
    return out;
  }
};

}  // namespace plans::system_test
