// Test helpers for the vcan programs (vcan_*.cpp), which run where vcan0 and vcan1 exist: inside
// User-Mode Linux via tests/uml/run-in-uml, or natively on a kernel with vcan. They send with their
// own raw sockets, independent of the code under test, and change links with ip(8).
#pragma once

#include "bridges/can/raw_frame.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <span>
#include <stdexcept>
#include <string>
#include <system_error>

namespace plans::socketcan::testing {

// A frame in cansend/candump notation ("300#0102", "18FEF100#01", "123#R3"), so that tests compare
// frames readably (RawFrame has no operator==).
inline std::string show(const can::RawFrame& f) {
  char buf[64];
  int n = std::snprintf(buf, sizeof buf, f.extended ? "%08X#" : "%03X#", f.id);
  if (f.rtr) {
    std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), "R%u", unsigned{f.len});
  } else {
    for (unsigned i = 0; i < f.len && i < 8; ++i)
      n += std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), "%02X", unsigned{f.data[i]});
    // Bytes beyond len must be zero: show any that are not.
    for (unsigned i = f.len; i < 8; ++i)
      if (f.data[i] != 0) n += std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n), "!%u=%02X", i, unsigned{f.data[i]});
  }
  return buf;
}

// Runs a shell command; the exit status (0 = success).
inline int sh(const std::string& command) {
  const int status = std::system(command.c_str());
  return status == -1 ? -1 : WEXITSTATUS(status);
}

// Fails the program at once when it does not run where vcan is.
class VcanEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    ASSERT_NE(::if_nametoindex("vcan0"), 0u)
        << "vcan0 does not exist: run this program through tests/uml/run-in-uml "
           "(ctest does: ctest -L vcan)";
  }
};

// A raw CAN socket that only sends (its own receive filter is empty, so nothing queues up on it).
class RawSender {
 public:
  explicit RawSender(const char* interface) : fd_(::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW)) {
    if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "sender socket");
    ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0);
    const int on = 1;
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0)
      throw std::system_error(errno, std::generic_category(), "sender CAN_RAW_FD_FRAMES");
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(::if_nametoindex(interface));
    if (addr.can_ifindex == 0 || ::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0)
      throw std::system_error(errno, std::generic_category(), std::string("sender bind ") + interface);
  }
  ~RawSender() { ::close(fd_); }
  RawSender(const RawSender&) = delete;
  RawSender& operator=(const RawSender&) = delete;

  // `id` with the CAN_EFF_FLAG/CAN_RTR_FLAG/CAN_ERR_FLAG bits as the kernel wants them.
  void send(canid_t id, std::initializer_list<std::uint8_t> data) {
    can_frame f{};
    f.can_id = id;
    f.len = static_cast<std::uint8_t>(data.size());
    std::copy(data.begin(), data.end(), f.data);
    write_all(&f, sizeof f);
  }
  void send_len(canid_t id, std::uint8_t len, std::uint8_t byte0 = 0, std::uint8_t byte1 = 0) {
    can_frame f{};
    f.can_id = id;
    f.len = len;
    f.data[0] = byte0;
    f.data[1] = byte1;
    write_all(&f, sizeof f);
  }
  // Classic frames in sendmmsg() batches of up to 64, the way bench/can_flood sends them.
  void send_many(std::span<const can::RawFrame> frames) {
    constexpr std::size_t kBatch = 64;
    std::array<can_frame, kBatch> k{};
    std::array<iovec, kBatch> iovs{};
    std::array<mmsghdr, kBatch> messages{};
    for (std::size_t done = 0; done < frames.size();) {
      const std::size_t n = std::min(kBatch, frames.size() - done);
      for (std::size_t i = 0; i < n; ++i) {
        const can::RawFrame& f = frames[done + i];
        k[i] = can_frame{};
        k[i].can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u) | (f.rtr ? CAN_RTR_FLAG : 0u);
        k[i].len = f.len;
        std::copy(f.data.begin(), f.data.end(), k[i].data);
        iovs[i] = {&k[i], sizeof k[i]};
        messages[i] = mmsghdr{};
        messages[i].msg_hdr.msg_iov = &iovs[i];
        messages[i].msg_hdr.msg_iovlen = 1;
      }
      const int sent = ::sendmmsg(fd_, messages.data(), static_cast<unsigned>(n), 0);
      if (sent <= 0) throw std::system_error(errno, std::generic_category(), "sender sendmmsg");
      done += static_cast<std::size_t>(sent);
    }
  }
  void send_fd(canid_t id, std::uint8_t len) {
    canfd_frame f{};
    f.can_id = id;
    f.len = len;
    f.flags = CANFD_BRS;
    write_all(&f, sizeof f);
  }

 private:
  void write_all(const void* frame, std::size_t size) {
    ssize_t n = ::write(fd_, frame, size);
    // A sender that saw its link go down (and come back) has that ENETDOWN pending; the kernel
    // reports it, once, on the next write.
    if (n < 0 && errno == ENETDOWN) n = ::write(fd_, frame, size);
    if (n != static_cast<ssize_t>(size))
      throw std::system_error(errno, std::generic_category(), "sender write");
  }
  int fd_;
};

}  // namespace plans::socketcan::testing
