// The NMEA 0183 checksum: the XOR of every character between '$' (or '!') and '*', sent as two
// hex digits after the '*'.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace plans::nmea {

// XOR of the bytes of `body` (the text between the start character and '*', both excluded).
std::uint8_t checksum(std::string_view body);

// "$" + body + "*" + two upper-case hex digits: a complete sentence without CR/LF.
std::string with_checksum(std::string_view body, char start = '$');

// The value of two hex digits ("7D", "7d"), or nullopt if `hex` is anything else.
std::optional<std::uint8_t> parse_hex_byte(std::string_view hex);

}  // namespace plans::nmea
