// Shared by the codec tests (test_codec*.cpp): frames built by hand, and decoding that expects a
// message of one type or a rejection.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <variant>

#include "bridges/can/codec.hpp"
#include "bridges/can/crc8.hpp"

namespace plans::can::test {

inline RawFrame make_frame(std::uint32_t id, std::array<std::uint8_t, 8> bytes) {
  RawFrame f;
  f.id = id;
  f.len = 8;
  f.data = bytes;
  return f;
}

// A frame with bytes 0–6 as given and a correct CRC, computed here from crc8 directly (not through
// the codec), so the tests also pin which bytes the CRC covers and in what order.
inline RawFrame signed_frame(std::uint32_t id, std::array<std::uint8_t, 7> payload) {
  std::array<std::uint8_t, 9> covered{static_cast<std::uint8_t>(id & 0xFF), static_cast<std::uint8_t>(id >> 8)};
  for (std::size_t i = 0; i < 7; ++i) covered[2 + i] = payload[i];
  RawFrame f;
  f.id = id;
  f.len = 8;
  for (std::size_t i = 0; i < 7; ++i) f.data[i] = payload[i];
  f.data[7] = crc8_sae_j1850(covered);
  return f;
}

template <typename T>
T decode_as(const Layout& layout, const RawFrame& frame) {
  const DecodeResult r = decode(layout, frame);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.rejection().message);
  if (!r.ok()) return T{};
  EXPECT_TRUE(std::holds_alternative<T>(r.message()));
  return std::get<T>(r.message());
}

inline Rejection reject(const Layout& layout, const RawFrame& frame) {
  const DecodeResult r = decode(layout, frame);
  EXPECT_FALSE(r.ok());
  return r.ok() ? Rejection{} : r.rejection();
}

}  // namespace plans::can::test
