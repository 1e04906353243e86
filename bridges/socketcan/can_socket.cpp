#include "bridges/socketcan/can_socket.hpp"

#include <linux/can/raw.h>
#include <linux/net_tstamp.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace plans::socketcan {

static_assert(kMaxFilterIds == CAN_RAW_FILTER_MAX);

namespace {

std::string hex(std::uint32_t value, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%0*X", digits, value);
  return buf;
}

std::string quoted(std::string_view name) { return "'" + std::string(name) + "'"; }

std::string describe_char(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (c == ' ') return "a space";
  if (std::isprint(u) != 0) return "'" + std::string(1, c) + "'";
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", u);
  return std::string("the byte ") + buf;
}

// What the errno means at this step, and what the user can do about it.
std::string explain(SocketStep step, int error_number, std::string_view interface) {
  const std::string name(interface);
  switch (step) {
    case SocketStep::create:
      if (error_number == EAFNOSUPPORT)
        return "cannot create a CAN socket: this kernel has no CAN support (try the UML harness: "
               "tests/uml/run-in-uml)";
      if (error_number == EPROTONOSUPPORT)
        return "cannot create a raw CAN socket: this kernel has CAN but no raw CAN protocol (load "
               "the can-raw module)";
      return "cannot create a CAN socket";
    case SocketStep::find_interface:
      if (error_number == ENODEV)
        return "no such network interface (check the name; a virtual one is created with 'ip link "
               "add dev " + name + " type vcan')";
      return "cannot look up the interface";
    case SocketStep::configure: return "cannot configure the CAN socket";
    case SocketStep::bind:
      if (error_number == ENODEV) return "cannot bind: not a CAN interface (or it has just disappeared)";
      return "cannot bind the CAN socket to the interface";
    case SocketStep::check_up:
      return "the interface is down (bring it up: ip link set " + name + " up)";
    case SocketStep::receive:
      if (error_number == ENETDOWN) return "the interface went down";
      if (error_number == ENODEV) return "the interface disappeared";
      return "receive failed";
  }
  return "failed";
}

[[noreturn]] void fail(SocketStep step, int error_number, std::string_view interface) {
  throw SocketError(step, error_number, interface);
}

template <typename T>
void set_option(int fd, int level, int option, const T& value, std::string_view interface) {
  if (::setsockopt(fd, level, option, &value, sizeof value) != 0)
    fail(SocketStep::configure, errno, interface);
}

ClockReading read_clocks() noexcept {
  ClockReading now;
  now.realtime = RealtimeClock::now();
  now.monotonic = MonotonicClock::now();
  return now;
}

ifreq interface_request(const std::string& interface) {
  ifreq req{};
  // check_interface_name() guarantees the name and its NUL fit IFNAMSIZ.
  std::memcpy(req.ifr_name, interface.c_str(), interface.size() + 1);
  return req;
}

}  // namespace

// recvmmsg()'s vector and what its entries point to. Room for a CAN FD frame per entry: anything
// larger (CAN XL) is cut and flagged MSG_TRUNC.
struct CanSocket::Batch {
  struct alignas(canfd_frame) FrameBuffer {
    std::byte bytes[CANFD_MTU];
  };
  struct alignas(cmsghdr) ControlBuffer {
    std::byte bytes[kControlBufferBytes];
  };
  std::array<FrameBuffer, kReceiveBatchFrames> frames{};
  std::array<ControlBuffer, kReceiveBatchFrames> controls{};
  std::array<iovec, kReceiveBatchFrames> iovs{};
  std::array<mmsghdr, kReceiveBatchFrames> messages{};
  std::array<Receipt, kReceiveBatchFrames> receipts{};

  // Entries the last call filled: the kernel rewrote their msg_controllen and msg_flags.
  std::size_t filled = kReceiveBatchFrames;

  // Points every entry at its buffers once, and resets what the last call changed.
  void prepare() noexcept {
    for (std::size_t i = 0; i < filled; ++i) {
      iovs[i] = {frames[i].bytes, sizeof frames[i].bytes};
      msghdr& m = messages[i].msg_hdr;
      m = msghdr{};
      m.msg_iov = &iovs[i];
      m.msg_iovlen = 1;
      m.msg_control = controls[i].bytes;
      m.msg_controllen = sizeof controls[i].bytes;
      messages[i].msg_len = 0;
    }
    filled = 0;
  }
};

void CanSocket::BatchDeleter::operator()(Batch* batch) const noexcept { delete batch; }

void check_interface_name(std::string_view name) {
  if (name.empty())
    throw std::invalid_argument(
        "CAN interface name is empty; expected the name of a network interface such as can0 or vcan0");
  if (name.size() >= IFNAMSIZ)
    throw std::invalid_argument("CAN interface name " + quoted(name) + " is " +
                                std::to_string(name.size()) + " characters long; Linux allows at most " +
                                std::to_string(IFNAMSIZ - 1));
  if (name == "." || name == "..")
    throw std::invalid_argument("CAN interface name " + quoted(name) +
                                " is not a valid network interface name");
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (c == '/' || c == ':' || std::isspace(static_cast<unsigned char>(c)) != 0 || c == '\0')
      throw std::invalid_argument("CAN interface name " + quoted(name) + " contains " +
                                  describe_char(c) + " at position " + std::to_string(i + 1) +
                                  "; network interface names cannot contain '/', ':' or whitespace");
  }
}

void check_socket_config(const SocketConfig& config) {
  check_interface_name(config.interface);
  if (config.ids.size() > kMaxFilterIds)
    throw std::invalid_argument("CAN filter for " + quoted(config.interface) + ": " +
                                std::to_string(config.ids.size()) +
                                " IDs configured; the kernel accepts at most " +
                                std::to_string(kMaxFilterIds) + " per socket");
  for (const FilterId& f : config.ids) {
    if (!f.extended && f.id > CAN_SFF_MASK)
      throw std::invalid_argument("CAN filter ID " + hex(f.id, 3) +
                                  " is not an 11-bit identifier (expected 0x000-0x7FF; mark it "
                                  "extended for a 29-bit one)");
    if (f.extended && f.id > CAN_EFF_MASK)
      throw std::invalid_argument("CAN filter ID " + hex(f.id, 8) +
                                  " (extended) is not a 29-bit identifier (expected "
                                  "0x00000000-0x1FFFFFFF)");
  }
  if (config.receive_buffer_bytes < 0)
    throw std::invalid_argument("CAN receive buffer size for " + quoted(config.interface) + " is " +
                                std::to_string(config.receive_buffer_bytes) +
                                " bytes; expected 0 (the kernel default) or a positive size");
}

std::vector<can_filter> kernel_filters(std::span<const FilterId> ids) {
  std::vector<can_filter> out;
  out.reserve(ids.size());
  for (const FilterId& f : ids) {
    // CAN_EFF_FLAG in the mask makes the format part of the match; CAN_RTR_FLAG is left out so
    // remote frames for the ID pass too.
    if (f.extended)
      out.push_back({f.id | CAN_EFF_FLAG, CAN_EFF_FLAG | CAN_EFF_MASK});
    else
      out.push_back({f.id, CAN_EFF_FLAG | CAN_SFF_MASK});
  }
  return out;
}

std::string socket_error_message(SocketStep step, int error_number, std::string_view interface) {
  const char* name = ::strerrorname_np(error_number);
  return "CAN interface " + quoted(interface) + ": " + explain(step, error_number, interface) + ": " +
         std::generic_category().message(error_number) + " (" +
         (name != nullptr ? name : "errno " + std::to_string(error_number)) + ")";
}

SocketError::SocketError(SocketStep step, int error_number, std::string_view interface)
    : std::system_error(error_number, std::generic_category()),
      step_(step),
      message_(socket_error_message(step, error_number, interface)) {}

CanSocket::CanSocket(const SocketConfig& config) : interface_(config.interface) {
  check_socket_config(config);

  fd_.reset(::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW));
  if (!fd_) fail(SocketStep::create, errno, interface_);

  ifindex_ = ::if_nametoindex(interface_.c_str());
  if (ifindex_ == 0) fail(SocketStep::find_interface, errno, interface_);

  const int fd = fd_.get();
  if (!config.ids.empty()) {
    const std::vector<can_filter> filters = kernel_filters(config.ids);
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                     static_cast<socklen_t>(filters.size() * sizeof(can_filter))) != 0)
      fail(SocketStep::configure, errno, interface_);
  }
  // Error frames and CAN FD frames are asked for only to be counted: without these options the
  // kernel would drop them before the socket, and a bus-off or a misconfigured FD sender would go
  // unnoticed.
  set_option(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, can_err_mask_t{CAN_ERR_MASK}, interface_);
  const int on = 1;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0 && errno != ENOPROTOOPT)
    fail(SocketStep::configure, errno, interface_);  // ENOPROTOOPT: a kernel without CAN FD sends none
  set_option(fd, SOL_SOCKET, SO_RXQ_OVFL, on, interface_);

  const int stamping = SOF_TIMESTAMPING_RX_SOFTWARE | SOF_TIMESTAMPING_SOFTWARE;
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPING, &stamping, sizeof stamping) == 0)
    timestamp_source_ = TimestampSource::timestamping;
  else if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) == 0)
    timestamp_source_ = TimestampSource::timestamp;

  if (config.receive_buffer_bytes > 0)
    set_option(fd, SOL_SOCKET, SO_RCVBUF, config.receive_buffer_bytes, interface_);

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(ifindex_);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0)
    fail(SocketStep::bind, errno, interface_);

  // Binding to a down interface succeeds but leaves ENETDOWN pending. Clear it before looking at
  // the flag: if the interface is up now, the stale error must not end the socket at its first
  // read; if it goes down after this point, the kernel sets a fresh one.
  int pending = 0;
  socklen_t pending_len = sizeof pending;
  (void)::getsockopt(fd, SOL_SOCKET, SO_ERROR, &pending, &pending_len);
  if (!interface_up()) fail(SocketStep::check_up, ENETDOWN, interface_);
  last_receive_time_ = MonotonicClock::now();  // nothing queued on the socket is older than this
  batch_.reset(new Batch());
}


Receipt CanSocket::take(std::span<const std::byte> bytes, const msghdr& msg, const ClockReading& now) {
  const Ancillary ancillary = parse_ancillary(msg);
  if (ancillary.drops_total) drops_total_ = *ancillary.drops_total;

  const auto decoded = decode_frame(bytes, msg.msg_flags);
  if (const auto* reason = std::get_if<RejectReason>(&decoded)) return Rejected{*reason, drops_total_};
  const MonotonicClock::time_point received = monotonic_receive_time(ancillary.kernel_time, now, last_receive_time_);
  last_receive_time_ = received;
  return ReceivedFrame{std::get<can::RawFrame>(decoded), ancillary.kernel_time, received, drops_total_};
}

Receipt CanSocket::receive() {
  // Room for a CAN FD frame: anything larger (CAN XL) is cut and flagged MSG_TRUNC.
  alignas(canfd_frame) std::byte frame[CANFD_MTU];
  alignas(cmsghdr) std::byte control[kControlBufferBytes];
  iovec iov{frame, sizeof frame};
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;

  ssize_t n = 0;
  do {
    n = ::recvmsg(fd_.get(), &msg, MSG_DONTWAIT);
  } while (n < 0 && errno == EINTR);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK) return NothingQueued{};
    fail(SocketStep::receive, errno, interface_);
  }
  return take(std::span<const std::byte>(frame, static_cast<std::size_t>(n)), msg, read_clocks());
}

std::span<const Receipt> CanSocket::receive_batch() {
  Batch& b = *batch_;
  b.prepare();
  int n = 0;
  do {
    n = ::recvmmsg(fd_.get(), b.messages.data(), static_cast<unsigned>(kReceiveBatchFrames), MSG_DONTWAIT,
                   nullptr);
  } while (n < 0 && errno == EINTR);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK) return {};
    fail(SocketStep::receive, errno, interface_);
  }
  const ClockReading now = read_clocks();
  const auto count = static_cast<std::size_t>(n);
  b.filled = count;
  for (std::size_t i = 0; i < count; ++i) {
    const mmsghdr& m = b.messages[i];
    const std::size_t bytes = std::min<std::size_t>(m.msg_len, sizeof b.frames[i].bytes);
    b.receipts[i] = take(std::span<const std::byte>(b.frames[i].bytes, bytes), m.msg_hdr, now);
  }
  return std::span<const Receipt>(b.receipts.data(), count);
}

bool CanSocket::wait_readable(std::chrono::milliseconds timeout) const {
  pollfd p{fd_.get(), POLLIN, 0};
  int n = 0;
  do {
    n = ::poll(&p, 1, static_cast<int>(timeout.count()));
  } while (n < 0 && errno == EINTR);
  return n > 0;
}

bool CanSocket::interface_up() const {
  ifreq req = interface_request(interface_);
  if (::ioctl(fd_.get(), SIOCGIFFLAGS, &req) != 0) return false;
  return (req.ifr_flags & IFF_UP) != 0;
}

}  // namespace plans::socketcan
