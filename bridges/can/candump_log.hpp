// The candump log format (`candump -l`, read by canplayer, log2asc): the format of DIR/can.log in a
// recorded session. One frame a line:
//
//   (1733000000.250000) can0 300#0102030405060708
//   └ seconds.microseconds ┘ └ interface ┘ └ ID#data ┘ [R|T]
//
// - Time: the kernel's receive time (CLOCK_REALTIME), seconds since 1970-01-01 UTC (POSIX, without
//   leap seconds), '.', exactly 6 digits of microseconds. candump writes the seconds zero-padded to
//   10 digits; fewer digits are accepted on input. Kept as integer microseconds, so a time is exact.
// - Interface: 1–15 characters (IFNAMSIZ), no white space. candump pads it on the left with spaces
//   when it logs several interfaces of different name lengths: runs of spaces are accepted.
// - Frame, as can-utils' lib.c prints and parses it: 3 hex digits = 11-bit ID (≤ 7FF), 8 hex digits =
//   29-bit extended ID (≤ 1FFFFFFF, flagged `extended`), '#', then 0–8 data bytes as hex pairs
//   (optionally separated by '.', as cansend accepts). Empty data `300#` is a zero-length frame.
//   `300#R` is a remote (RTR) frame: parsed and flagged `rtr`, with an optional DLC digit (`300#R5`);
//   the codec then treats it as foreign traffic. Hex is accepted in either case and written in upper
//   case, as can-utils does.
// - Optional " R" / " T" after the frame: the direction (received / transmitted) that `candump -x -l`
//   and asc2log append.
// Not supported (rejected with a message): CAN FD (`##`), error frames (8-digit IDs with bit 29,
// CAN_ERR_FLAG, set) and the Classic CAN DLC > 8 suffix (`_`): PLANS uses classic data frames only.
// Lines that do not start with '(' are comments to canplayer (candump writes "DROPCOUNT: …" lines into
// its logs); CandumpReader skips them, parse_candump_line() rejects them.
#pragma once

#include "bridges/can/raw_frame.hpp"

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace plans::can {

using LogTime = std::chrono::sys_time<std::chrono::microseconds>;

/// The optional direction suffix of a log line.
enum class Direction : std::uint8_t { unspecified, rx, tx };

struct LogRecord {
  LogTime time{};         // receive time, µs since 1970-01-01 UTC (kernel CLOCK_REALTIME)
  std::string interface;  // "can0"
  RawFrame frame;
  Direction direction = Direction::unspecified;

  friend bool operator==(const LogRecord& a, const LogRecord& b) {
    return a.time == b.time && a.interface == b.interface && a.frame.id == b.frame.id && a.frame.len == b.frame.len &&
           a.frame.data == b.frame.data && a.frame.extended == b.frame.extended && a.frame.rtr == b.frame.rtr &&
           a.direction == b.direction;
  }
};

/// A parsed line or the reason it is not one.
class LogParseResult {
 public:
  // Implicit on purpose: the parser returns either alternative directly.
  LogParseResult(LogRecord record) : value_(std::move(record)) {}
  LogParseResult(std::string error) : value_(std::move(error)) {}

  bool ok() const { return std::holds_alternative<LogRecord>(value_); }
  /// Precondition: ok().
  const LogRecord& record() const { return std::get<LogRecord>(value_); }
  /// What is wrong, naming the part of the line ("timestamp: …", "frame: …"). Precondition: !ok().
  const std::string& error() const { return std::get<std::string>(value_); }

 private:
  std::variant<LogRecord, std::string> value_;
};

/// Parse one line (a trailing "\n" or "\r\n" and trailing blanks are allowed).
LogParseResult parse_candump_line(std::string_view line);

/// The line candump would write for `record`, without the newline: byte-identical to candump's
/// (10-digit zero-padded seconds, upper-case hex). Throws std::invalid_argument for a record no log can
/// hold (time before 1970, empty or over-long interface name or one with white space, an ID beyond 11
/// or 29 bits, length over 8).
std::string format_candump_line(const LogRecord& record);

/// Reads a log line by line, skipping comment lines (not starting with '(') and blank lines, as
/// canplayer does. The stream must outlive the reader.
class CandumpReader {
 public:
  explicit CandumpReader(std::istream& in) : in_(in) {}

  struct Line {
    std::size_t number = 0;  // 1-based line number in the stream
    LogParseResult result;   // on error the message starts with "line N: "
  };
  /// The next frame line, or empty at the end of the stream.
  std::optional<Line> next();

  /// Comment and blank lines skipped so far.
  std::size_t skipped_lines() const { return skipped_; }

 private:
  std::istream& in_;
  std::size_t line_number_ = 0;
  std::size_t skipped_ = 0;
};

}  // namespace plans::can
