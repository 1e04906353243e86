// SerialPort on a real pty: raw 8N1 at the configured baud, byte-exact I/O, clear open errors.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "bridges/serial/serial_port.hpp"
#include "tests/serial/pty_pair.hpp"

namespace plans::serial {
namespace {

using testing::PtyPair;

std::string error_of(const PortConfig& config) {
  try {
    SerialPort port(config);
  } catch (const SerialError& e) {
    return e.what();
  }
  return "no error";
}

int errno_of(const PortConfig& config) {
  try {
    SerialPort port(config);
  } catch (const SerialError& e) {
    return e.error_number();
  }
  return 0;
}

std::string read_port(SerialPort& port, std::size_t n) {
  std::string out;
  while (out.size() < n) {
    pollfd fd{port.fd(), POLLIN, 0};
    if (::poll(&fd, 1, 5000) <= 0) break;
    std::array<std::byte, 64> buffer{};
    const IoResult r = port.read_some(buffer);
    if (r.status != IoStatus::ok) break;
    for (std::size_t i = 0; i < r.bytes; ++i) out.push_back(static_cast<char>(buffer[i]));
  }
  return out;
}

TEST(SerialPort, ConfiguresADefaultPtyAsRaw8N1) {
  PtyPair pty(/*raw=*/false);
  termios before{};
  ASSERT_EQ(::tcgetattr(pty.slave(), &before), 0);
  // A fresh pty is in cooked mode: what the port must undo.
  ASSERT_NE(before.c_lflag & (ICANON | ECHO), 0U);
  ASSERT_NE(before.c_oflag & OPOST, 0U);

  SerialPort port({pty.slave_path(), 115200, false});
  EXPECT_EQ(port.device(), pty.slave_path());
  EXPECT_EQ(port.baud_bps(), 115200U);

  termios tio{};
  ASSERT_EQ(::tcgetattr(pty.slave(), &tio), 0);
  EXPECT_EQ(::cfgetispeed(&tio), static_cast<speed_t>(B115200));
  EXPECT_EQ(::cfgetospeed(&tio), static_cast<speed_t>(B115200));
  EXPECT_EQ(tio.c_lflag & (ICANON | ECHO | ECHONL | ISIG | IEXTEN), 0U);
  EXPECT_EQ(tio.c_iflag & (ICRNL | INLCR | IGNCR | ISTRIP | IXON | IXOFF | IXANY | BRKINT), 0U);
  EXPECT_EQ(tio.c_oflag & OPOST, 0U);
  EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_EQ(tio.c_cflag & (PARENB | CSTOPB | CRTSCTS), 0U);
  EXPECT_EQ(tio.c_cflag & (CLOCAL | CREAD), static_cast<tcflag_t>(CLOCAL | CREAD));

  const int status_flags = ::fcntl(port.fd(), F_GETFL);
  EXPECT_NE(status_flags & O_NONBLOCK, 0);
  EXPECT_NE(::fcntl(port.fd(), F_GETFD) & FD_CLOEXEC, 0);
}

class EveryBaud : public ::testing::TestWithParam<std::uint32_t> {};

speed_t expected_speed(std::uint32_t baud) {
  switch (baud) {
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
      return B0;
  }
}

TEST_P(EveryBaud, IsAppliedToTheDevice) {
  PtyPair pty;
  SerialPort port({pty.slave_path(), GetParam(), false});
  termios tio{};
  ASSERT_EQ(::tcgetattr(pty.slave(), &tio), 0);
  EXPECT_EQ(::cfgetospeed(&tio), expected_speed(GetParam()));
  EXPECT_EQ(::cfgetispeed(&tio), expected_speed(GetParam()));
  EXPECT_TRUE(is_supported_baud(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(SerialPort, EveryBaud, ::testing::ValuesIn(kSupportedBauds));

TEST(SerialPort, ABadBaudNamesTheValueAndTheAllowedOnes) {
  for (const std::uint32_t bad : {0U, 1200U, 9601U, 921600U}) {
    EXPECT_FALSE(is_supported_baud(bad)) << bad;
    const std::string message = error_of({"/dev/null", bad, false});
    EXPECT_NE(message.find("baud " + std::to_string(bad) + " is not supported"), std::string::npos)
        << message;
    EXPECT_NE(message.find("4800, 9600, 19200, 38400, 57600, 115200, 230400, 460800"),
              std::string::npos)
        << message;
    EXPECT_EQ(errno_of({"/dev/null", bad, false}), 0);
  }
  EXPECT_THROW(check_baud(14400), SerialError);
  EXPECT_NO_THROW(check_baud(4800));
}

TEST(SerialPort, TheBaudIsCheckedBeforeTheDeviceIsTouched) {
  const std::string message = error_of({"/nonexistent/ttyPLANS0", 1234, false});
  EXPECT_NE(message.find("1234"), std::string::npos) << message;
  EXPECT_EQ(message.find("/nonexistent"), std::string::npos) << message;
}

TEST(SerialPort, AMissingDeviceNamesThePathAndTheReason) {
  const PortConfig config{"/nonexistent/ttyPLANS0", 9600, false};
  const std::string message = error_of(config);
  EXPECT_NE(message.find("'/nonexistent/ttyPLANS0'"), std::string::npos) << message;
  EXPECT_NE(message.find("cannot open"), std::string::npos) << message;
  EXPECT_NE(message.find("No such file or directory"), std::string::npos) << message;
  EXPECT_EQ(errno_of(config), ENOENT);
}

TEST(SerialPort, AnEmptyPathIsRejected) {
  EXPECT_NE(error_of({"", 9600, false}).find("path is empty"), std::string::npos);
}

TEST(SerialPort, AFileThatIsNotATerminalIsRejected) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("plans-serial-" + std::to_string(::getpid()));
  std::ofstream(file) << "not a tty\n";
  for (const std::string& path : {std::string("/dev/null"), file.string()}) {
    const std::string message = error_of({path, 9600, false});
    EXPECT_NE(message.find("'" + path + "'"), std::string::npos) << message;
    EXPECT_NE(message.find("not a terminal"), std::string::npos) << message;
    EXPECT_EQ(errno_of({path, 9600, false}), ENOTTY);
  }
  std::filesystem::remove(file);
}

TEST(SerialPort, MovesBytesUnchangedBothWays) {
  PtyPair pty(/*raw=*/false);  // cooked at first: the port's raw mode must stop any translation
  SerialPort port({pty.slave_path(), 9600, false});

  // CR, LF, NUL, XON/XOFF, Ctrl-C and 8-bit bytes all pass through a raw port.
  const std::string in = std::string("$GPGGA,1\r\n") + '\0' + "\x11\x13\x03\x7f\xff\x80" + "x\ry\n";
  pty.write_master(in);
  EXPECT_EQ(read_port(port, in.size()), in);

  std::array<std::byte, 16> buffer{};
  EXPECT_EQ(port.read_some(buffer).status, IoStatus::would_block);

  const std::string out = "$PPLVH,123519.00,1.25,-0.50,152.3*4A\r\n";
  const IoResult w = port.write_some(std::as_bytes(std::span(out)));
  ASSERT_EQ(w.status, IoStatus::ok);
  EXPECT_EQ(w.bytes, out.size());
  EXPECT_EQ(pty.read_master_until([&](const std::string& s) { return s.size() >= out.size(); }),
            out);
}

TEST(SerialPort, AFullOutputBufferIsReportedAsWouldBlock) {
  PtyPair pty;
  SerialPort port({pty.slave_path(), 9600, false});
  const std::string block(4096, 'x');
  std::size_t accepted = 0;
  IoResult r;
  // Nobody reads the master: the kernel's buffer fills (well below 64 MiB).
  for (int i = 0; i < 16384; ++i) {
    r = port.write_some(std::as_bytes(std::span(block)));
    if (r.status != IoStatus::ok) break;
    accepted += r.bytes;
  }
  EXPECT_EQ(r.status, IoStatus::would_block);
  EXPECT_GT(accepted, 0U);
}

TEST(SerialPort, AHangUpReadsAsEndOfFileOrAnError) {
  PtyPair pty;
  SerialPort port({pty.slave_path(), 9600, false});
  pty.hang_up();
  pollfd fd{port.fd(), POLLIN, 0};
  ASSERT_EQ(::poll(&fd, 1, 5000), 1);
  EXPECT_NE(fd.revents & POLLHUP, 0);
  std::array<std::byte, 16> buffer{};
  const IoResult r = port.read_some(buffer);
  EXPECT_TRUE(r.status == IoStatus::end_of_file ||
              (r.status == IoStatus::error && r.error_number == EIO))
      << static_cast<int>(r.status) << " " << r.error_number;
}

TEST(SerialPort, ExclusiveAccessSetsTiocexcl) {
  PtyPair pty;
  {
    SerialPort shared({pty.slave_path(), 9600, false});
    int exclusive = -1;
    ASSERT_EQ(::ioctl(shared.fd(), TIOCGEXCL, &exclusive), 0);
    EXPECT_EQ(exclusive, 0);
  }
  SerialPort port({pty.slave_path(), 9600, true});
  EXPECT_TRUE(port.exclusive());
  int exclusive = 0;
  ASSERT_EQ(::ioctl(port.fd(), TIOCGEXCL, &exclusive), 0);
  EXPECT_EQ(exclusive, 1);
  if (::geteuid() != 0) {  // root (CAP_SYS_ADMIN) may open an exclusive tty anyway
    EXPECT_EQ(errno_of({pty.slave_path(), 9600, false}), EBUSY);
  }
}

TEST(SerialPort, ClosesItsDescriptorWhenDestroyedOrMovedFrom) {
  PtyPair pty;
  int fd = -1;
  {
    SerialPort port({pty.slave_path(), 9600, false});
    SerialPort moved(std::move(port));
    fd = moved.fd();
    EXPECT_GE(fd, 0);
    EXPECT_NE(::fcntl(fd, F_GETFD), -1);
  }
  EXPECT_EQ(::fcntl(fd, F_GETFD), -1);
  EXPECT_EQ(errno, EBADF);
}

}  // namespace
}  // namespace plans::serial
