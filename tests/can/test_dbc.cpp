// bridges/plans.dbc itself: the DBC is what other tools use to decode PLANS frames, so it must parse
// cleanly, hold exactly the contract's six messages at their IDs, and describe the same set of
// fields as the decoder (test_dbc_codec.cpp checks that both put every field at the same bits).
#include <gtest/gtest.h>

#include <cstdint>
#include <set>
#include <string>
#include <utility>

#include "bridges/can/codec.hpp"
#include "tests/can/test_dbc_fixtures.hpp"

namespace plans::can {
namespace {

using namespace test;  // the DBC reader and the decoder's signal names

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

}  // namespace
}  // namespace plans::can
