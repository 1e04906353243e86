// bridges/plans.dbc against the codec: every signal in the DBC must sit where the codec puts the
// field, with the codec's scale, offset and sign, and the codec must keep no bit outside the DBC's
// signals.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include "bridges/can/codec.hpp"
#include "bridges/can/crc8.hpp"
#include "tests/can/test_dbc_fixtures.hpp"

namespace plans::can {
namespace {

using namespace test;  // the DBC reader and the decoder's signal names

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
