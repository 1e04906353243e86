// The serial device the NMEA receiver hangs off: a tty (USB-serial adapter, UART) or a pty slave
// (a simulator, socat, a test), opened non-blocking in raw 8N1 mode at one of the usual NMEA bauds.
// This layer moves bytes only; it does not know about sentences (bridges/nmea frames and parses
// them).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

#include "bridges/io/unique_fd.hpp"

namespace plans::serial {

// A serial port could not be opened or configured. what() names the device (or the field) and what
// was expected; error_number() is the errno behind it, 0 when there is none (a bad baud).
class SerialError : public std::runtime_error {
 public:
  explicit SerialError(const std::string& message, int error_number = 0)
      : std::runtime_error(message), error_number_(error_number) {}
  [[nodiscard]] int error_number() const noexcept { return error_number_; }

 private:
  int error_number_;
};

// The bauds a port accepts, in bit/s: the NMEA 0183 rate (4800) and the rates receivers are
// commonly set to. Anything else is a configuration mistake, not a rate to approximate.
inline constexpr std::array<std::uint32_t, 8> kSupportedBauds{4800,  9600,   19200,  38400,
                                                              57600, 115200, 230400, 460800};

[[nodiscard]] bool is_supported_baud(std::uint32_t baud_bps) noexcept;

// Throws SerialError "serial baud 1234 is not supported; expected one of 4800, 9600, ..." unless
// baud_bps is in kSupportedBauds.
void check_baud(std::uint32_t baud_bps);

struct PortConfig {
  // A tty (/dev/ttyUSB0, /dev/ttyACM0, /dev/serial/by-id/...), a pty slave (/dev/pts/N) or a
  // symlink to either; the link is followed at every open, so it can be repointed.
  std::string device;
  // Line speed, bit/s, one of kSupportedBauds. 9600 is what most current receivers ship with;
  // NMEA 0183 proper is 4800. Ignored by a pty, but still set and read back.
  std::uint32_t baud_bps = 9600;
  // TIOCEXCL: further open()s of the device fail with EBUSY while this port is open, so a stray
  // `cat` or ModemManager cannot steal bytes. Processes with CAP_SYS_ADMIN (root) bypass it.
  bool exclusive = false;
};

// How one non-blocking read() or write() ended.
enum class IoStatus {
  ok,           // `bytes` were transferred (a read reports ok only with bytes > 0)
  would_block,  // EAGAIN: nothing to read now / the output buffer is full
  end_of_file,  // read() returned 0: the line was hung up (USB unplug, pty master closed)
  error,        // any other errno, in `error_number` (EIO and ENXIO mean the device is gone)
};

struct IoResult {
  IoStatus status = IoStatus::ok;
  std::size_t bytes = 0;
  int error_number = 0;
};

// An open, configured serial port (RAII: the fd is closed with the object). Opened with
// O_NOCTTY (never becomes the controlling terminal), O_NONBLOCK (the link's poll loop does the
// waiting) and O_CLOEXEC. The termios state is raw (cfmakeraw: no echo, no canonical lines, no
// CR/LF translation in either direction), 8 data bits, no parity, 1 stop bit, CLOCAL|CREAD (modem
// control lines ignored), no hardware (CRTSCTS) or software (IXON/IXOFF) flow control.
// Input already buffered by the driver is not flushed: the NMEA framer resynchronises on '$'.
class SerialPort {
 public:
  // Opens and configures config.device. Throws SerialError for a bad baud (checked first, before
  // touching the device), an empty path, an open() failure ("cannot open serial device '/dev/x': No
  // such file or directory"), a device that is not a terminal, or termios/ioctl failures.
  explicit SerialPort(const PortConfig& config);

  [[nodiscard]] int fd() const noexcept { return fd_.get(); }
  [[nodiscard]] const std::string& device() const noexcept { return device_; }
  [[nodiscard]] std::uint32_t baud_bps() const noexcept { return baud_bps_; }
  [[nodiscard]] bool exclusive() const noexcept { return exclusive_; }

  // One non-blocking read() into `buffer`, which must not be empty (EINTR is retried).
  [[nodiscard]] IoResult read_some(std::span<std::byte> buffer) noexcept;
  // One non-blocking write() of a prefix of `bytes`; a short count is normal when the driver's
  // buffer is nearly full, and the caller resumes from there (EINTR is retried).
  [[nodiscard]] IoResult write_some(std::span<const std::byte> bytes) noexcept;

 private:
  io::UniqueFd fd_;
  std::string device_;
  std::uint32_t baud_bps_ = 0;
  bool exclusive_ = false;
};

}  // namespace plans::serial
