// bridges/plans.dbc against the codec: the DBC is what other tools use to decode PLANS frames, so every
// signal in it must sit where the codec puts the field, with the codec's scale, offset and sign, and
// the two must describe the same set of fields. A small DBC reader (BO_, SG_, VAL_) lives here.
#include "bridges/can/codec.hpp"
#include "bridges/can/crc8.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace plans::can {
namespace {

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
bool parse_bo(const std::string& line, DbcMessage& m) {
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
bool parse_sg(const std::string& line, DbcSignal& s) {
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
bool parse_val(const std::string& line, std::uint32_t& id, std::string& signal,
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

Dbc read_dbc(const std::string& path) {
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

const Dbc& plans_dbc() {
  static const Dbc dbc = read_dbc(PLANS_SOURCE_DATA_DIR "/../bridges/plans.dbc");
  return dbc;
}

// --- generic signal access, from the DBC's parameters alone ---------------------------------------

std::uint64_t mask_of(unsigned length) { return length >= 64 ? ~0ULL : (1ULL << length) - 1; }

std::uint64_t frame_bits(const RawFrame& f) {
  std::uint64_t bits = 0;
  for (unsigned i = 0; i < 8; ++i) bits |= static_cast<std::uint64_t>(f.data[i]) << (8 * i);
  return bits;
}

long long extract_raw(const RawFrame& f, const DbcSignal& s) {
  const std::uint64_t raw = (frame_bits(f) >> s.start) & mask_of(s.length);
  if (s.is_signed && ((raw >> (s.length - 1)) & 1U) != 0) {
    return static_cast<long long>(raw | ~mask_of(s.length));  // sign-extend
  }
  return static_cast<long long>(raw);
}

void insert_raw(RawFrame& f, const DbcSignal& s, long long raw) {
  std::uint64_t bits = frame_bits(f);
  bits &= ~(mask_of(s.length) << s.start);
  bits |= (static_cast<std::uint64_t>(raw) & mask_of(s.length)) << s.start;
  for (unsigned i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>((bits >> (8 * i)) & 0xFFU);
}

double physical(const DbcSignal& s, long long raw) { return static_cast<double>(raw) * s.scale + s.offset; }
long long raw_min(const DbcSignal& s) { return std::llround((s.min - s.offset) / s.scale); }
long long raw_max(const DbcSignal& s) { return std::llround((s.max - s.offset) / s.scale); }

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

constexpr MessageKind kKinds[] = {MessageKind::odometer, MessageKind::gyro,     MessageKind::fluxvalve,
                                  MessageKind::mag3,     MessageKind::attitude, MessageKind::baro};

std::string dbc_name(MessageKind kind) {
  std::string name(to_string(kind));
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return name;
}

const DbcMessage* find_message(MessageKind kind) {
  for (const DbcMessage& m : plans_dbc().messages) {
    if (m.name == dbc_name(kind)) return &m;
  }
  return nullptr;
}

// Random integers with the range ends drawn often, so the edges are always exercised.
long long draw(std::mt19937_64& rng, long long lo, long long hi) {
  const int pick = std::uniform_int_distribution<int>(0, 9)(rng);
  if (pick == 0) return lo;
  if (pick == 1) return hi;
  return std::uniform_int_distribution<long long>(lo, hi)(rng);
}

Message random_message(MessageKind kind, std::mt19937_64& rng) {
  const auto flag = [&] { return draw(rng, 0, 1) == 1; };
  switch (kind) {
    case MessageKind::odometer:
      return Odometer{static_cast<std::uint32_t>(draw(rng, 0, 0xFFFFFFFF)),
                      static_cast<std::uint16_t>(draw(rng, 0, 0xFFFF)), flag(), flag(), 0};
    case MessageKind::gyro: {
      Gyro g;
      g.heading_deg = static_cast<double>(draw(rng, 0, 35999)) / 100.0;
      if (draw(rng, 0, 4) != 0) g.turn_rate_dps = static_cast<double>(draw(rng, -32767, 32767)) / 100.0;
      g.mode = static_cast<GyroMode>(draw(rng, 0, 3));
      g.settled = flag();
      g.fault = flag();
      return g;
    }
    case MessageKind::fluxvalve: {
      Fluxvalve f;
      do {
        f.sin_raw = static_cast<std::int16_t>(draw(rng, -32768, 32767));
        f.cos_raw = static_cast<std::int16_t>(draw(rng, -32768, 32767));
      } while (f.sin_raw == 0 && f.cos_raw == 0);
      f.fault = flag();
      return f;
    }
    case MessageKind::mag3:
      return Mag3{static_cast<double>(draw(rng, -32768, 32767)) * 10.0,
                  static_cast<double>(draw(rng, -32768, 32767)) * 10.0,
                  static_cast<double>(draw(rng, -32768, 32767)) * 10.0, flag(), 0};
    case MessageKind::attitude:
      return Attitude{static_cast<double>(draw(rng, -9000, 9000)) / 100.0,
                      static_cast<double>(draw(rng, -18000, 18000)) / 100.0, flag(), 0};
    case MessageKind::baro:
      return Baro{static_cast<double>(draw(rng, 0, 0xFFFFFFFF)) / 10.0,
                  static_cast<double>(draw(rng, -32768, 32767)) / 100.0, flag(), 0};
  }
  return Odometer{};
}

void expect_same_value(double dbc, double decoded, const std::string& what) {
  EXPECT_NEAR(dbc, decoded, 1e-9 * std::max(1.0, std::abs(decoded))) << what;
}

// --- the file itself ------------------------------------------------------------------------------

TEST(Dbc, ParsesCleanly) {
  const Dbc& dbc = plans_dbc();
  EXPECT_TRUE(dbc.errors.empty()) << "not understood: " << (dbc.errors.empty() ? "" : dbc.errors.front());
  EXPECT_EQ(dbc.messages.size(), kMessageCount);
}

TEST(Dbc, HasExactlyTheSixMessagesAtTheDefaultIds) {
  const Layout layout;
  std::set<std::string> names;
  for (const DbcMessage& m : plans_dbc().messages) names.insert(m.name);
  std::set<std::string> expected;
  for (const MessageKind kind : kKinds) expected.insert(dbc_name(kind));
  EXPECT_EQ(names, expected);
  for (const MessageKind kind : kKinds) {
    const DbcMessage* m = find_message(kind);
    ASSERT_NE(m, nullptr) << dbc_name(kind);
    EXPECT_EQ(m->id, layout.id(kind)) << m->name;
    EXPECT_EQ(m->dlc, 8U) << m->name;
  }
}

TEST(Dbc, SignalSetsEqualTheDecodersFields) {
  for (const MessageKind kind : kKinds) {
    const DbcMessage* m = find_message(kind);
    ASSERT_NE(m, nullptr);
    std::set<std::string> in_dbc;
    for (const DbcSignal& s : m->signals) EXPECT_TRUE(in_dbc.insert(s.name).second) << "duplicate " << s.name;
    std::set<std::string> in_decoder;
    for (const auto& [name, binding] : bindings(kind)) in_decoder.insert(name);
    EXPECT_EQ(in_dbc, in_decoder) << m->name;
  }
}

TEST(Dbc, SignalsAreLittleEndianDisjointAndInsideTheFrame) {
  for (const DbcMessage& m : plans_dbc().messages) {
    std::uint64_t used = 0;
    for (const DbcSignal& s : m.signals) {
      EXPECT_TRUE(s.little_endian) << m.name << "." << s.name;
      ASSERT_GE(s.length, 1U);
      ASSERT_LE(s.start + s.length, 64U) << m.name << "." << s.name;
      const std::uint64_t bits = mask_of(s.length) << s.start;
      EXPECT_EQ(used & bits, 0U) << m.name << "." << s.name << " overlaps another signal";
      used |= bits;
      EXPECT_EQ(s.receivers, "PLANS") << m.name << "." << s.name;
    }
  }
}

// The frame fields every message shares, as the contract fixes them.
TEST(Dbc, CounterFaultAndCrcWhereTheContractPutsThem) {
  for (const DbcMessage& m : plans_dbc().messages) {
    for (const DbcSignal& s : m.signals) {
      if (s.name == "Counter") {
        EXPECT_EQ(s.start, 48U);
        EXPECT_EQ(s.length, 4U);
      }
      if (s.name == "SensorFault") {
        EXPECT_EQ(s.start, 53U) << m.name;
      }
      if (s.name == "Reverse") {
        EXPECT_EQ(s.start, 52U) << m.name;
      }
      if (s.name == "CRC") {
        EXPECT_EQ(s.start, 56U);
        EXPECT_EQ(s.length, 8U);
      }
    }
  }
}

TEST(Dbc, ValueTablesMatchTheDecoder) {
  const Layout layout;
  const auto& values = plans_dbc().values;
  const auto mode = values.find({layout.id(MessageKind::gyro), "Mode"});
  ASSERT_NE(mode, values.end());
  EXPECT_EQ(mode->second.size(), 4U);
  for (const auto g : {GyroMode::off, GyroMode::settling, GyroMode::gyrocompass, GyroMode::directional}) {
    const auto it = mode->second.find(static_cast<int>(g));
    ASSERT_NE(it, mode->second.end());
    EXPECT_EQ(it->second, to_string(g));
  }
  const auto rate = values.find({layout.id(MessageKind::gyro), "TurnRate"});
  ASSERT_NE(rate, values.end());
  ASSERT_EQ(rate->second.size(), 1U);
  EXPECT_EQ(rate->second.begin()->first, -32768);
}

// --- the DBC and the codec agree on every signal ----------------------------------------------------

// Messages encoded by the codec, read back with nothing but the DBC's parameters.
TEST(DbcAgreesWithCodec, EncodedMessagesReadBackThroughTheDbc) {
  const Layout layout;
  std::mt19937_64 rng(19860101);
  for (const MessageKind kind : kKinds) {
    const DbcMessage* dbc = find_message(kind);
    ASSERT_NE(dbc, nullptr);
    const auto bind = bindings(kind);
    for (int trial = 0; trial < 1000; ++trial) {
      Message sent = random_message(kind, rng);
      const auto counter = static_cast<std::uint8_t>(draw(rng, 0, 15));
      const RawFrame frame = encode(layout, sent, counter);
      std::visit([&](auto& m) { m.counter = counter; }, sent);
      ASSERT_EQ(frame.id, dbc->id);
      const DecodeResult decoded = decode(layout, frame);
      ASSERT_TRUE(decoded.ok()) << decoded.rejection().message;
      EXPECT_TRUE(decoded.message() == sent) << dbc->name << " trial " << trial;
      for (const DbcSignal& s : dbc->signals) {
        const double value = physical(s, extract_raw(frame, s));
        const std::string what = dbc->name + "." + s.name + " trial " + std::to_string(trial);
        expect_same_value(value, bind.at(s.name)(decoded.message(), frame), what);
        expect_same_value(value, bind.at(s.name)(sent, frame), what);
        EXPECT_GE(value, s.min - 1e-9) << what;
        EXPECT_LE(value, s.max + 1e-9) << what;
      }
    }
  }
}

// Frames built from the DBC alone (any raw value inside each signal's [min|max]) decode to the DBC's
// values, and the codec re-encodes them to the very same bytes: no bit the codec reads or writes lies
// outside the DBC's signals.
TEST(DbcAgreesWithCodec, FramesBuiltFromTheDbcDecodeAndReencodeIdentically) {
  const Layout layout;
  std::mt19937_64 rng(20241214);
  for (const MessageKind kind : kKinds) {
    const DbcMessage* dbc = find_message(kind);
    ASSERT_NE(dbc, nullptr);
    const auto bind = bindings(kind);
    const DbcSignal* crc = nullptr;
    for (const DbcSignal& s : dbc->signals) {
      if (s.name == "CRC") crc = &s;
    }
    ASSERT_NE(crc, nullptr);
    for (int trial = 0; trial < 1000; ++trial) {
      RawFrame frame;
      frame.id = dbc->id;
      frame.len = static_cast<std::uint8_t>(dbc->dlc);
      for (const DbcSignal& s : dbc->signals) {
        if (&s != crc) insert_raw(frame, s, draw(rng, raw_min(s), raw_max(s)));
      }
      if (kind == MessageKind::fluxvalve && frame.data[0] == 0 && frame.data[1] == 0 && frame.data[2] == 0 &&
          frame.data[3] == 0) {
        continue;  // sine = cosine = 0 carries no heading and is rejected by design
      }
      // The CRC as the contract defines it, computed from the bytes the DBC signals filled.
      std::array<std::uint8_t, 9> covered{static_cast<std::uint8_t>(frame.id & 0xFF),
                                          static_cast<std::uint8_t>(frame.id >> 8)};
      std::copy_n(frame.data.begin(), 7, covered.begin() + 2);
      insert_raw(frame, *crc, crc8_sae_j1850(covered));
      const DecodeResult decoded = decode(layout, frame);
      ASSERT_TRUE(decoded.ok()) << dbc->name << " trial " << trial << ": " << decoded.rejection().message;
      for (const DbcSignal& s : dbc->signals) {
        expect_same_value(physical(s, extract_raw(frame, s)), bind.at(s.name)(decoded.message(), frame),
                          dbc->name + "." + s.name + " trial " + std::to_string(trial));
      }
      const RawFrame again = encode(layout, decoded.message(), counter_of(decoded.message()));
      EXPECT_EQ(again.data, frame.data) << dbc->name << " trial " << trial;
    }
  }
}

// Arbitrary frames (random bytes 0–6, a correct CRC): whatever decodes, the codec re-encodes to the
// same frame with exactly the bits outside the DBC's signals cleared. So the codec keeps (reads and
// writes) every bit a DBC signal covers and no other bit: a field added to the codec but not to the
// DBC fails here even if no binding above knows of it.
TEST(DbcAgreesWithCodec, TheBitsTheCodecKeepsAreExactlyTheDbcSignals) {
  const Layout layout;
  std::mt19937_64 rng(1986);
  for (const MessageKind kind : kKinds) {
    const DbcMessage* dbc = find_message(kind);
    ASSERT_NE(dbc, nullptr);
    std::uint64_t covered_bits = 0;
    for (const DbcSignal& s : dbc->signals) covered_bits |= mask_of(s.length) << s.start;
    int decoded_count = 0;
    for (int trial = 0; trial < 4000; ++trial) {
      RawFrame frame;
      frame.id = dbc->id;
      frame.len = 8;
      for (std::size_t i = 0; i < 7; ++i) frame.data[i] = static_cast<std::uint8_t>(draw(rng, 0, 255));
      if (kind == MessageKind::gyro) frame.data[4] &= 0x03;  // keep most gyro frames valid: mode 0–3
      frame.data[7] = frame_crc(frame.id, std::span<const std::uint8_t, 7>(frame.data.data(), 7));
      const DecodeResult decoded = decode(layout, frame);
      if (!decoded.ok()) continue;
      ++decoded_count;
      const RawFrame again = encode(layout, decoded.message(), counter_of(decoded.message()));
      RawFrame masked = frame;
      const std::uint64_t bits = frame_bits(frame) & covered_bits;
      for (unsigned i = 0; i < 8; ++i) masked.data[i] = static_cast<std::uint8_t>((bits >> (8 * i)) & 0xFFU);
      // The CRC covers the reserved bits too, so compare bytes 0–6 and recompute the expected CRC.
      masked.data[7] = frame_crc(masked.id, std::span<const std::uint8_t, 7>(masked.data.data(), 7));
      ASSERT_EQ(again.data, masked.data) << dbc->name << " trial " << trial;
    }
    EXPECT_GT(decoded_count, 300) << dbc->name;  // the check really ran
  }
}

}  // namespace
}  // namespace plans::can
