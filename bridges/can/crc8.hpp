// CRC-8/SAE-J1850, the checksum in byte 7 of every PLANS sensor frame.
// Parameters (Rocksoft/Williams model): width 8, poly 0x1D, init 0xFF, refin false, refout false,
// xorout 0xFF; check value 0x4B for the ASCII bytes "123456789".
#pragma once

#include <cstdint>
#include <span>

namespace plans::can {

/// CRC-8/SAE-J1850 of `bytes`, table-driven (one lookup per byte).
std::uint8_t crc8_sae_j1850(std::span<const std::uint8_t> bytes);

/// The same CRC computed bit by bit from the polynomial, without a table. Slower; kept as the
/// reference the table is tested against.
std::uint8_t crc8_sae_j1850_bitwise(std::span<const std::uint8_t> bytes);

}  // namespace plans::can
