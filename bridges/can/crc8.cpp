#include "bridges/can/crc8.hpp"

#include <array>

namespace plans::can {
namespace {

constexpr std::uint8_t kPoly = 0x1D;
constexpr std::uint8_t kInit = 0xFF;
constexpr std::uint8_t kXorOut = 0xFF;

// One byte through the MSB-first shift register, starting from `reg` already xored with the byte.
constexpr std::uint8_t shift_byte(std::uint8_t reg) {
  for (int bit = 0; bit < 8; ++bit) {
    const bool msb = (reg & 0x80U) != 0;
    reg = static_cast<std::uint8_t>(reg << 1U);
    if (msb) reg ^= kPoly;
  }
  return reg;
}

constexpr std::array<std::uint8_t, 256> make_table() {
  std::array<std::uint8_t, 256> table{};
  for (unsigned i = 0; i < table.size(); ++i) table[i] = shift_byte(static_cast<std::uint8_t>(i));
  return table;
}

constexpr std::array<std::uint8_t, 256> kTable = make_table();

}  // namespace

std::uint8_t crc8_sae_j1850(std::span<const std::uint8_t> bytes) {
  std::uint8_t reg = kInit;
  for (const std::uint8_t b : bytes) reg = kTable[static_cast<std::uint8_t>(reg ^ b)];
  return static_cast<std::uint8_t>(reg ^ kXorOut);
}

std::uint8_t crc8_sae_j1850_bitwise(std::span<const std::uint8_t> bytes) {
  std::uint8_t reg = kInit;
  for (const std::uint8_t b : bytes) {
    reg ^= b;
    for (int bit = 0; bit < 8; ++bit) {
      if ((reg & 0x80U) != 0) {
        reg = static_cast<std::uint8_t>((reg << 1U) ^ kPoly);
      } else {
        reg = static_cast<std::uint8_t>(reg << 1U);
      }
    }
  }
  return static_cast<std::uint8_t>(reg ^ kXorOut);
}

}  // namespace plans::can
