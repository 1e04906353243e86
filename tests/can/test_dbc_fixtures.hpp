// Shared by the DBC tests (test_dbc*.cpp): a minimal reader of bridges/plans.dbc (BO_, SG_, VAL_),
// signal access from the DBC's parameters alone, and what the decoder calls each signal.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <variant>
#include <vector>

#include "bridges/can/codec.hpp"

namespace plans::can::test {

// --- a minimal DBC reader -------------------------------------------------------------------------

struct DbcSignal {
  std::string name;
  unsigned start = 0;   // bit position of the LSB (Intel byte order), bit = byte · 8 + bit in byte
  unsigned length = 0;  // bits
  bool little_endian = true;
  bool is_signed = false;
  double scale = 1.0;
  double offset = 0.0;
  double min = 0.0;
  double max = 0.0;
  std::string unit;
  std::string receivers;
};

struct DbcMessage {
  std::uint32_t id = 0;
  std::string name;
  unsigned dlc = 0;
  std::string transmitter;
  std::vector<DbcSignal> signals;
};

struct Dbc {
  std::vector<DbcMessage> messages;
  std::map<std::pair<std::uint32_t, std::string>, std::map<long long, std::string>> values;  // VAL_
  std::vector<std::string> errors;                                                          // lines not understood
};

// Reads a DBC line left to right; any mismatch makes it fail (and the line is reported).
class Cursor {
 public:
  explicit Cursor(std::string_view text) : text_(text) {}

  bool ok() const { return ok_; }
  // The literal `word` after optional white space.
  Cursor& expect(std::string_view word) {
    skip_space();
    if (text_.substr(pos_, word.size()) != word) ok_ = false;
    pos_ += ok_ ? word.size() : 0;
    return *this;
  }
  // An identifier (letters, digits, '_') after optional white space.
  std::string identifier() {
    skip_space();
    const std::size_t start = pos_;
    while (pos_ < text_.size() && is_identifier_char(text_[pos_])) ++pos_;
    if (pos_ == start) ok_ = false;
    return std::string(text_.substr(start, pos_ - start));
  }
  // Everything from the next non-space up to `stop` (not included, not consumed), trimmed.
  std::string until(char stop) {
    skip_space();
    const std::size_t end = text_.find(stop, pos_);
    if (end == std::string_view::npos) {
      ok_ = false;
      return {};
    }
    std::string_view part = text_.substr(pos_, end - pos_);
    pos_ = end;
    while (!part.empty() && std::isspace(static_cast<unsigned char>(part.front())) != 0) part.remove_prefix(1);
    while (!part.empty() && std::isspace(static_cast<unsigned char>(part.back())) != 0) part.remove_suffix(1);
    return std::string(part);
  }
  double number(char stop) {
    const std::string part = until(stop);
    double value = 0;
    const auto res = std::from_chars(part.data(), part.data() + part.size(), value);
    if (part.empty() || res.ec != std::errc() || res.ptr != part.data() + part.size()) ok_ = false;
    return value;
  }
  char character() {
    if (pos_ >= text_.size()) {
      ok_ = false;
      return '\0';
    }
    return text_[pos_++];
  }
  // The rest of the line, trimmed (not consumed).
  std::string rest() const {
    std::string_view part = text_.substr(std::min(pos_, text_.size()));
    while (!part.empty() && std::isspace(static_cast<unsigned char>(part.front())) != 0) part.remove_prefix(1);
    while (!part.empty() && std::isspace(static_cast<unsigned char>(part.back())) != 0) part.remove_suffix(1);
    return std::string(part);
  }

 private:
  static bool is_identifier_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }
  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_])) != 0) ++pos_;
  }
  std::string_view text_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

// BO_ <id> <name>: <dlc> <transmitter>
inline bool parse_bo(const std::string& line, DbcMessage& m) {
  Cursor c(line);
  c.expect("BO_");
  m.id = static_cast<std::uint32_t>(c.number(' '));
  m.name = c.identifier();
  c.expect(":");
  m.dlc = static_cast<unsigned>(c.number(' '));
  m.transmitter = c.identifier();
  return c.ok();
}

// SG_ <name> : <start>|<length>@<order><sign> (<scale>,<offset>) [<min>|<max>] "<unit>" <receivers>
inline bool parse_sg(const std::string& line, DbcSignal& s) {
  Cursor c(line);
  c.expect("SG_");
  s.name = c.identifier();
  c.expect(":");
  s.start = static_cast<unsigned>(c.number('|'));
  c.expect("|");
  s.length = static_cast<unsigned>(c.number('@'));
  c.expect("@");
  const char order = c.character();
  const char sign = c.character();
  s.little_endian = order == '1';
  s.is_signed = sign == '-';
  c.expect("(");
  s.scale = c.number(',');
  c.expect(",");
  s.offset = c.number(')');
  c.expect(")").expect("[");
  s.min = c.number('|');
  c.expect("|");
  s.max = c.number(']');
  c.expect("]").expect("\"");
  s.unit = c.until('"');
  c.expect("\"");
  s.receivers = c.rest();
  return c.ok() && (order == '0' || order == '1') && (sign == '+' || sign == '-') && !s.receivers.empty();
}

// VAL_ <id> <signal> <value> "<text>" ... ;
inline bool parse_val(const std::string& line, std::uint32_t& id, std::string& signal,
                      std::map<long long, std::string>& table) {
  Cursor c(line);
  c.expect("VAL_");
  id = static_cast<std::uint32_t>(c.number(' '));
  signal = c.identifier();
  while (c.ok() && c.rest() != ";") {
    const std::string value = c.until('"');
    c.expect("\"");
    const std::string text = c.until('"');
    c.expect("\"");
    long long v = 0;
    const auto res = std::from_chars(value.data(), value.data() + value.size(), v);
    if (value.empty() || res.ec != std::errc() || res.ptr != value.data() + value.size()) return false;
    table[v] = text;
  }
  return c.ok() && !table.empty();
}

inline Dbc read_dbc(const std::string& path) {
  Dbc dbc;
  std::ifstream in(path);
  if (!in) {
    dbc.errors.push_back("cannot open " + path);
    return dbc;
  }
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t first = line.find_first_not_of(" \t");
    const std::string_view head =
        first == std::string::npos ? std::string_view{} : std::string_view(line).substr(first);
    bool ok = true;
    if (head.starts_with("BO_ ")) {
      DbcMessage m;
      ok = parse_bo(line, m);
      if (ok) dbc.messages.push_back(m);
    } else if (head.starts_with("SG_ ")) {
      DbcSignal s;
      ok = parse_sg(line, s) && !dbc.messages.empty();
      if (ok) dbc.messages.back().signals.push_back(s);
    } else if (head.starts_with("VAL_ ")) {
      std::uint32_t id = 0;
      std::string signal;
      std::map<long long, std::string> table;
      ok = parse_val(line, id, signal, table);
      if (ok) dbc.values[{id, signal}] = table;
    }
    if (!ok) dbc.errors.push_back(line);
  }
  return dbc;
}

inline const Dbc& plans_dbc() {
  static const Dbc dbc = read_dbc(PLANS_SOURCE_DATA_DIR "/../bridges/plans.dbc");
  return dbc;
}

// --- generic signal access, from the DBC's parameters alone ---------------------------------------

inline std::uint64_t mask_of(unsigned length) { return length >= 64 ? ~0ULL : (1ULL << length) - 1; }

inline std::uint64_t frame_bits(const RawFrame& f) {
  std::uint64_t bits = 0;
  for (unsigned i = 0; i < 8; ++i) bits |= static_cast<std::uint64_t>(f.data[i]) << (8 * i);
  return bits;
}

inline long long extract_raw(const RawFrame& f, const DbcSignal& s) {
  const std::uint64_t raw = (frame_bits(f) >> s.start) & mask_of(s.length);
  if (s.is_signed && ((raw >> (s.length - 1)) & 1U) != 0) {
    return static_cast<long long>(raw | ~mask_of(s.length));  // sign-extend
  }
  return static_cast<long long>(raw);
}

inline void insert_raw(RawFrame& f, const DbcSignal& s, long long raw) {
  std::uint64_t bits = frame_bits(f);
  bits &= ~(mask_of(s.length) << s.start);
  bits |= (static_cast<std::uint64_t>(raw) & mask_of(s.length)) << s.start;
  for (unsigned i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>((bits >> (8 * i)) & 0xFFU);
}

inline double physical(const DbcSignal& s, long long raw) {
  return static_cast<double>(raw) * s.scale + s.offset;
}
inline long long raw_min(const DbcSignal& s) { return std::llround((s.min - s.offset) / s.scale); }
inline long long raw_max(const DbcSignal& s) { return std::llround((s.max - s.offset) / s.scale); }

// --- what the decoder calls each signal -------------------------------------------------------------

using Binding = std::function<double(const Message&, const RawFrame&)>;

template <typename T, typename F>
Binding field(F f) {
  return [f](const Message& m, const RawFrame&) { return static_cast<double>(f(std::get<T>(m))); };
}

// Every field of every decoded struct, by the name its signal has in the DBC. The CRC is no struct
// field: its binding is the CRC the codec requires for the frame.
std::map<std::string, Binding> bindings(MessageKind kind) {
  std::map<std::string, Binding> b;
  b["Counter"] = [](const Message& m, const RawFrame&) { return static_cast<double>(counter_of(m)); };
  b["SensorFault"] = [](const Message& m, const RawFrame&) { return fault_of(m) ? 1.0 : 0.0; };
  b["CRC"] = [](const Message&, const RawFrame& f) {
    return static_cast<double>(frame_crc(f.id, std::span<const std::uint8_t, 7>(f.data.data(), 7)));
  };
  switch (kind) {
    case MessageKind::odometer:
      b["PulseCount"] = field<Odometer>([](const Odometer& m) { return m.pulse_count; });
      b["SensorTime"] = field<Odometer>([](const Odometer& m) { return m.sensor_time_ms; });
      b["Reverse"] = field<Odometer>([](const Odometer& m) { return m.reverse; });
      break;
    case MessageKind::gyro:
      b["Heading"] = field<Gyro>([](const Gyro& m) { return m.heading_deg; });
      // "None" is raw −32768 in the DBC (VAL_ "none"), physically −327.68.
      b["TurnRate"] = field<Gyro>([](const Gyro& m) { return m.turn_rate_dps.value_or(-327.68); });
      b["Mode"] = field<Gyro>([](const Gyro& m) { return static_cast<int>(m.mode); });
      b["Settled"] = field<Gyro>([](const Gyro& m) { return m.settled; });
      break;
    case MessageKind::fluxvalve:
      b["Sine"] = field<Fluxvalve>([](const Fluxvalve& m) { return m.sin_raw; });
      b["Cosine"] = field<Fluxvalve>([](const Fluxvalve& m) { return m.cos_raw; });
      break;
    case MessageKind::mag3:
      b["Bx"] = field<Mag3>([](const Mag3& m) { return m.bx_nt; });
      b["By"] = field<Mag3>([](const Mag3& m) { return m.by_nt; });
      b["Bz"] = field<Mag3>([](const Mag3& m) { return m.bz_nt; });
      break;
    case MessageKind::attitude:
      b["Pitch"] = field<Attitude>([](const Attitude& m) { return m.pitch_deg; });
      b["Roll"] = field<Attitude>([](const Attitude& m) { return m.roll_deg; });
      break;
    case MessageKind::baro:
      b["Pressure"] = field<Baro>([](const Baro& m) { return m.pressure_pa; });
      b["Temperature"] = field<Baro>([](const Baro& m) { return m.temperature_c; });
      break;
  }
  return b;
}

inline constexpr MessageKind kKinds[] = {MessageKind::odometer, MessageKind::gyro,
                                         MessageKind::fluxvalve, MessageKind::mag3,
                                         MessageKind::attitude, MessageKind::baro};

inline std::string dbc_name(MessageKind kind) {
  std::string name(to_string(kind));
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return name;
}

inline const DbcMessage* find_message(MessageKind kind) {
  for (const DbcMessage& m : plans_dbc().messages) {
    if (m.name == dbc_name(kind)) return &m;
  }
  return nullptr;
}

}  // namespace plans::can::test
