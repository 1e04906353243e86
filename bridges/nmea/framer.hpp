// Splits a byte stream from a receiver (serial port, pty, file) into NMEA lines and parses them.
//
// Feed chunks of any size, cut anywhere; each complete line comes out once, in order, with its
// ParseResult. Rules:
//  - a line starts at '$' or '!' and ends at CR or LF (CR LF, LF and lone CR all work);
//  - bytes outside a line (binary protocols sharing the port, line noise, text) are skipped and
//    counted in garbage_bytes; CR and LF between lines are not garbage;
//  - inside a line, a byte that is not printable ASCII means the '$' was not the start of a
//    sentence (binary data often holds 0x24): the bytes so far are counted as garbage and
//    framing resumes after them;
//  - a '$' or '!' inside a line starts a new line: the interrupted one (a receiver that cut a
//    sentence short) comes out as bad_syntax and counts in syntax_errors;
//  - a line longer than max_line_length characters (start character to the last one before the
//    terminator) is dropped without parsing and counted in overlong. NMEA's limit is 82
//    including CR LF; real receivers exceed it (long GSV/GSA of multi-GNSS receivers), so the
//    default accepts up to 256.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "bridges/nmea/parser.hpp"

namespace plans::nmea {

struct FramerCounters {
  std::uint64_t sentences = 0;      // lines decoded (Status::ok)
  std::uint64_t bad_checksum = 0;   // Status::bad_checksum
  std::uint64_t syntax_errors = 0;  // Status::bad_syntax, including interrupted lines
  std::uint64_t unsupported = 0;    // well-formed sentences of other types
  std::uint64_t overlong = 0;       // lines longer than max_line_length, dropped
  std::uint64_t garbage_bytes = 0;  // bytes that belonged to no line
  bool operator==(const FramerCounters&) const = default;
};

struct FramedLine {
  std::string text;    // the line as received, without CR/LF
  ParseResult result;  // parse(text), or bad_syntax for an interrupted line
};

class Framer {
 public:
  static constexpr std::size_t kDefaultMaxLineLength = 256;

  explicit Framer(std::size_t max_line_length = kDefaultMaxLineLength);

  // The lines completed by `bytes`, in order (ok, unsupported and bad lines alike: look at
  // result.status). Overlong lines and garbage produce no entry, only counts.
  std::vector<FramedLine> feed(std::string_view bytes);
  // End of stream: a last line without its terminator, if any (a file that does not end in a
  // newline). The framer is then empty and may be fed again.
  std::vector<FramedLine> finish();

  const FramerCounters& counters() const { return counters_; }
  std::size_t max_line_length() const { return max_line_length_; }

 private:
  enum class State { between, in_line, overlong };
  void complete(std::vector<FramedLine>& out);
  void count(const ParseResult& r);

  std::size_t max_line_length_;
  State state_ = State::between;
  std::string line_;
  FramerCounters counters_;
};

}  // namespace plans::nmea
