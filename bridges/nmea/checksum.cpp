#include "bridges/nmea/checksum.hpp"

namespace plans::nmea {

namespace {

std::optional<int> hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;  // NMEA says upper case; receivers do not all listen
  return std::nullopt;
}

}  // namespace

std::uint8_t checksum(std::string_view body) {
  std::uint8_t sum = 0;
  for (char c : body) sum ^= static_cast<std::uint8_t>(c);
  return sum;
}

std::string with_checksum(std::string_view body, char start) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  const std::uint8_t sum = checksum(body);
  std::string out;
  out.reserve(body.size() + 4);
  out += start;
  out += body;
  out += '*';
  out += kHex[sum >> 4];
  out += kHex[sum & 0xF];
  return out;
}

std::optional<std::uint8_t> parse_hex_byte(std::string_view hex) {
  if (hex.size() != 2) return std::nullopt;
  const auto hi = hex_digit(hex[0]);
  const auto lo = hex_digit(hex[1]);
  if (!hi || !lo) return std::nullopt;
  return static_cast<std::uint8_t>(*hi * 16 + *lo);
}

}  // namespace plans::nmea
