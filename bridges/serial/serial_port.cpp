#include "bridges/serial/serial_port.hpp"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <system_error>

namespace plans::serial {
namespace {

std::string errno_text(int error_number) { return std::system_category().message(error_number); }

std::string supported_bauds_text() {
  std::string text;
  for (const std::uint32_t baud : kSupportedBauds) {
    if (!text.empty()) text += ", ";
    text += std::to_string(baud);
  }
  return text;
}

speed_t speed_constant(std::uint32_t baud_bps) {
  switch (baud_bps) {
    case 4800:
      return B4800;
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    default:
      break;
  }
  check_baud(baud_bps);  // throws: only a supported baud reaches here
  return B0;
}

[[noreturn]] void fail(const std::string& device, const std::string& what, int error_number) {
  throw SerialError("serial device '" + device + "': " + what + ": " + errno_text(error_number),
                    error_number);
}

// Raw 8N1, receiver enabled, modem lines ignored, no flow control of either kind.
void make_raw_8n1(termios& tio, speed_t speed) {
  ::cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  // With O_NONBLOCK these only matter to a later blocking reader; one byte, no inter-byte timer.
  tio.c_cc[VMIN] = 1;
  tio.c_cc[VTIME] = 0;
  ::cfsetispeed(&tio, speed);
  ::cfsetospeed(&tio, speed);
}

// tcsetattr() succeeds if ANY of the requested changes took, so read the state back.
bool is_raw_8n1(const termios& tio, speed_t speed) {
  const bool speed_ok = ::cfgetispeed(&tio) == speed && ::cfgetospeed(&tio) == speed;
  const bool frame_ok = (tio.c_cflag & CSIZE) == CS8 && (tio.c_cflag & (PARENB | CSTOPB)) == 0;
  const bool raw_ok = (tio.c_lflag & (ICANON | ECHO | ISIG | IEXTEN)) == 0 &&
                      (tio.c_iflag & (ICRNL | INLCR | IGNCR | ISTRIP | IXON | IXOFF)) == 0 &&
                      (tio.c_oflag & OPOST) == 0;
  return speed_ok && frame_ok && raw_ok;
}

}  // namespace

bool is_supported_baud(std::uint32_t baud_bps) noexcept {
  return std::find(kSupportedBauds.begin(), kSupportedBauds.end(), baud_bps) !=
         kSupportedBauds.end();
}

void check_baud(std::uint32_t baud_bps) {
  if (!is_supported_baud(baud_bps)) {
    throw SerialError("serial baud " + std::to_string(baud_bps) +
                      " is not supported; expected one of " + supported_bauds_text());
  }
}

SerialPort::SerialPort(const PortConfig& config)
    : device_(config.device), baud_bps_(config.baud_bps), exclusive_(config.exclusive) {
  const speed_t speed = speed_constant(config.baud_bps);
  if (device_.empty()) throw SerialError("serial device path is empty; expected e.g. /dev/ttyUSB0");

  fd_.reset(::open(device_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
  if (!fd_) fail(device_, "cannot open", errno);

  termios tio{};
  if (::tcgetattr(fd_.get(), &tio) != 0) {
    const int error_number = errno;
    if (error_number == ENOTTY) fail(device_, "not a terminal (expected a tty or a pty)", ENOTTY);
    fail(device_, "cannot read the terminal settings", error_number);
  }
  make_raw_8n1(tio, speed);
  if (::tcsetattr(fd_.get(), TCSANOW, &tio) != 0) {
    fail(device_, "cannot set raw 8N1 at " + std::to_string(baud_bps_) + " baud", errno);
  }
  termios applied{};
  if (::tcgetattr(fd_.get(), &applied) != 0) fail(device_, "cannot read back the settings", errno);
  if (!is_raw_8n1(applied, speed)) {
    throw SerialError("serial device '" + device_ + "': the driver did not accept raw 8N1 at " +
                      std::to_string(baud_bps_) + " baud");
  }

  if (exclusive_ && ::ioctl(fd_.get(), TIOCEXCL) != 0) {
    fail(device_, "cannot take exclusive access (TIOCEXCL)", errno);
  }
}

IoResult SerialPort::read_some(std::span<std::byte> buffer) noexcept {
  assert(!buffer.empty());  // read() of 0 bytes returns 0, which would look like a hang-up
  for (;;) {
    const ssize_t n = ::read(fd_.get(), buffer.data(), buffer.size());
    if (n > 0) return {IoStatus::ok, static_cast<std::size_t>(n), 0};
    if (n == 0) return {IoStatus::end_of_file, 0, 0};
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return {IoStatus::would_block, 0, 0};
    return {IoStatus::error, 0, errno};
  }
}

IoResult SerialPort::write_some(std::span<const std::byte> bytes) noexcept {
  for (;;) {
    const ssize_t n = ::write(fd_.get(), bytes.data(), bytes.size());
    if (n >= 0) return {IoStatus::ok, static_cast<std::size_t>(n), 0};
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return {IoStatus::would_block, 0, 0};
    return {IoStatus::error, 0, errno};
  }
}

}  // namespace plans::serial
