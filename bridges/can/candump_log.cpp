#include "bridges/can/candump_log.hpp"

#include <array>
#include <limits>
#include <stdexcept>

namespace plans::can {
namespace {

constexpr std::size_t kMaxInterfaceLength = 15;  // IFNAMSIZ − 1
constexpr std::uint32_t kMaxStandardId = 0x7FF;
constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFF;
constexpr std::uint32_t kErrorFlag = 0x20000000;  // CAN_ERR_FLAG as lib.c prints it in an 8-digit ID
constexpr std::int64_t kMicrosPerSecond = 1'000'000;
// Largest seconds value whose microsecond count (plus a fraction) still fits an int64.
constexpr std::int64_t kMaxSeconds = std::numeric_limits<std::int64_t>::max() / kMicrosPerSecond - 1;

bool is_blank(char c) { return c == ' ' || c == '\t'; }
bool is_space(char c) { return is_blank(c) || c == '\r' || c == '\n'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

constexpr std::array<char, 16> kHexUpper = {'0', '1', '2', '3', '4', '5', '6', '7',
                                            '8', '9', 'A', 'B', 'C', 'D', 'E', 'F'};

void append_hex(std::string& out, std::uint32_t value, int digits) {
  for (int i = digits - 1; i >= 0; --i) out.push_back(kHexUpper[(value >> (4U * static_cast<unsigned>(i))) & 0xFU]);
}

std::string quoted(std::string_view text) { return "'" + std::string(text) + "'"; }

// "(seconds.micros)" at the start of `text`; advances `text` past it. Returns the error or empty.
std::string parse_time(std::string_view& text, LogTime& time) {
  if (text.empty() || text.front() != '(') return "timestamp: expected '(' at the start of the line";
  std::size_t i = 1;
  std::int64_t seconds = 0;
  const std::size_t seconds_start = i;
  while (i < text.size() && is_digit(text[i])) {
    const int digit = text[i] - '0';
    if (seconds > (kMaxSeconds - digit) / 10) {
      return "timestamp: seconds out of range";
    }
    seconds = seconds * 10 + digit;
    ++i;
  }
  if (i == seconds_start) return "timestamp: expected seconds (digits) after '('";
  if (i >= text.size() || text[i] != '.') return "timestamp: expected '.' between seconds and microseconds";
  ++i;
  const std::size_t micros_start = i;
  std::int64_t micros = 0;
  while (i < text.size() && is_digit(text[i]) && i - micros_start < 6) {
    micros = micros * 10 + (text[i] - '0');
    ++i;
  }
  if (i - micros_start != 6 || (i < text.size() && is_digit(text[i]))) {
    return "timestamp: expected exactly 6 digits of microseconds after '.'";
  }
  if (i >= text.size() || text[i] != ')') return "timestamp: expected ')' after the microseconds";
  time = LogTime(std::chrono::microseconds(seconds * kMicrosPerSecond + micros));
  text.remove_prefix(i + 1);
  return {};
}

std::string_view take_token(std::string_view& text) {
  std::size_t n = 0;
  while (n < text.size() && !is_space(text[n])) ++n;
  const std::string_view token = text.substr(0, n);
  text.remove_prefix(n);
  return token;
}

std::size_t skip_blanks(std::string_view& text) {
  std::size_t n = 0;
  while (n < text.size() && is_blank(text[n])) ++n;
  text.remove_prefix(n);
  return n;
}

// "ID#data" as can-utils' parse_canframe() reads a classic frame. Returns the error or empty.
std::string parse_frame(std::string_view token, RawFrame& frame) {
  const std::size_t hash = token.find('#');
  if (hash == std::string_view::npos) return "frame: expected ID#data, no '#' in " + quoted(token);
  const std::string_view id_text = token.substr(0, hash);
  if (id_text.size() != 3 && id_text.size() != 8) {
    return "frame: the ID must be 3 hex digits (11-bit) or 8 (29-bit extended), got " + quoted(id_text);
  }
  std::uint32_t id = 0;
  for (const char c : id_text) {
    const int v = hex_value(c);
    if (v < 0) return "frame: ID " + quoted(id_text) + " is not hexadecimal";
    id = (id << 4U) | static_cast<std::uint32_t>(v);
  }
  frame = RawFrame{};
  frame.extended = id_text.size() == 8;
  if (!frame.extended && id > kMaxStandardId) {
    return "frame: standard ID " + quoted(id_text) + " exceeds 11 bits (7FF)";
  }
  if (frame.extended && (id & kErrorFlag) != 0) {
    return "frame: ID " + quoted(id_text) +
           " has the error-frame flag (20000000) set: error frames are not supported";
  }
  if (frame.extended && id > kMaxExtendedId) {
    return "frame: extended ID " + quoted(id_text) + " exceeds 29 bits (1FFFFFFF)";
  }
  frame.id = id;

  std::string_view data = token.substr(hash + 1);
  if (!data.empty() && data.front() == '#') {
    return "frame: CAN FD frames ('##') are not supported: PLANS uses classic CAN";
  }
  if (!data.empty() && data.front() == 'R') {
    frame.rtr = true;
    data.remove_prefix(1);
    if (data.empty()) return {};
    const int dlc = hex_value(data.front());
    if (data.size() != 1 || dlc < 0 || dlc > 8) {
      return "frame: remote frame " + quoted(token) + ": expected at most one DLC digit 0-8 after 'R'";
    }
    frame.len = static_cast<std::uint8_t>(dlc);
    return {};
  }
  std::size_t len = 0;
  std::size_t i = 0;
  while (i < data.size()) {
    if (data[i] == '.' && len > 0) {  // byte separator, as cansend accepts
      ++i;
      continue;
    }
    if (data[i] == '_') return "frame: the Classic CAN DLC suffix ('_') is not supported";
    const int hi = hex_value(data[i]);
    const int lo = i + 1 < data.size() ? hex_value(data[i + 1]) : -1;
    if (hi < 0 || lo < 0) {
      return "frame: data " + quoted(data) + " must be pairs of hex digits (byte " + std::to_string(len) + ")";
    }
    if (len == frame.data.size()) return "frame: data " + quoted(data) + " has more than 8 bytes";
    frame.data[len++] = static_cast<std::uint8_t>((hi << 4) | lo);
    i += 2;
  }
  if (!data.empty() && data.back() == '.') return "frame: data " + quoted(data) + " ends with '.'";
  frame.len = static_cast<std::uint8_t>(len);
  return {};
}

}  // namespace

LogParseResult parse_candump_line(std::string_view line) {
  while (!line.empty() && is_space(line.back())) line.remove_suffix(1);
  if (line.empty()) return std::string("empty line");
  std::string_view rest = line;
  LogRecord record;
  if (std::string error = parse_time(rest, record.time); !error.empty()) return error;

  if (rest.empty()) return std::string("interface: missing after the timestamp");
  if (skip_blanks(rest) == 0) return std::string("expected a space after the timestamp");
  const std::string_view interface = take_token(rest);
  if (interface.empty()) return std::string("interface: missing after the timestamp");
  if (interface.size() > kMaxInterfaceLength) {
    return "interface: name " + quoted(interface) + " is longer than 15 characters";
  }
  record.interface = std::string(interface);

  if (skip_blanks(rest) == 0) return "frame: missing after interface " + quoted(interface);
  if (std::string error = parse_frame(take_token(rest), record.frame); !error.empty()) return error;

  if (skip_blanks(rest) > 0 && !rest.empty()) {
    const std::string_view suffix = take_token(rest);
    if (suffix == "R") {
      record.direction = Direction::rx;
    } else if (suffix == "T") {
      record.direction = Direction::tx;
    } else {
      return "unexpected " + quoted(suffix) + " after the frame (only a direction R or T may follow)";
    }
    skip_blanks(rest);
  }
  if (!rest.empty()) return "unexpected " + quoted(rest) + " after the frame";
  return record;
}

std::string format_candump_line(const LogRecord& record) {
  const std::int64_t micros = record.time.time_since_epoch().count();
  if (micros < 0) throw std::invalid_argument("candump log: time before 1970 cannot be written");
  const std::string& name = record.interface;
  if (name.empty() || name.size() > kMaxInterfaceLength) {
    throw std::invalid_argument("candump log: interface name " + quoted(name) + " must be 1-15 characters");
  }
  for (const char c : name) {
    if (is_space(c)) {
      throw std::invalid_argument("candump log: interface name " + quoted(name) + " contains white space");
    }
  }
  const RawFrame& f = record.frame;
  if (f.id > (f.extended ? kMaxExtendedId : kMaxStandardId)) {
    std::string id;
    append_hex(id, f.id, 8);
    throw std::invalid_argument("candump log: ID " + id + " exceeds " + (f.extended ? "29" : "11") + " bits");
  }
  if (f.len > f.data.size()) {
    throw std::invalid_argument("candump log: length " + std::to_string(f.len) + " exceeds 8");
  }

  std::string seconds = std::to_string(micros / kMicrosPerSecond);
  if (seconds.size() < 10) seconds.insert(0, 10 - seconds.size(), '0');
  std::string fraction = std::to_string(micros % kMicrosPerSecond);
  fraction.insert(0, 6 - fraction.size(), '0');

  std::string out;
  out.reserve(64);
  out += '(';
  out += seconds;
  out += '.';
  out += fraction;
  out += ") ";
  out += name;
  out += ' ';
  append_hex(out, f.id, f.extended ? 8 : 3);
  out += '#';
  if (f.rtr) {
    out += 'R';
    if (f.len > 0) out += kHexUpper[f.len];  // lib.c prints a nonzero RTR DLC
  } else {
    for (std::size_t i = 0; i < f.len; ++i) append_hex(out, f.data[i], 2);
  }
  if (record.direction == Direction::rx) out += " R";
  if (record.direction == Direction::tx) out += " T";
  return out;
}

std::optional<CandumpReader::Line> CandumpReader::next() {
  std::string text;
  while (std::getline(in_, text)) {
    ++line_number_;
    if (text.empty() || text.front() != '(') {
      ++skipped_;
      continue;
    }
    LogParseResult result = parse_candump_line(text);
    if (!result.ok()) result = "line " + std::to_string(line_number_) + ": " + result.error();
    return Line{line_number_, std::move(result)};
  }
  return std::nullopt;
}

}  // namespace plans::can
