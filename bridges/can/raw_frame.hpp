// A classic CAN frame as it crosses the boundary between the SocketCAN socket and the codec.
#pragma once

#include <array>
#include <cstdint>

namespace plans::can {

/// One classic CAN 2.0 frame. `id` is the 11-bit (or, with `extended`, 29-bit) identifier without
/// the EFF/RTR/ERR flag bits; `len` is the DLC in bytes (0–8); bytes beyond `len` are zero.
struct RawFrame {
  std::uint32_t id = 0;
  std::uint8_t len = 0;
  std::array<std::uint8_t, 8> data{};
  bool extended = false;
  bool rtr = false;
};

}  // namespace plans::can
