#include "daemon/config/decimal.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace plans::config::detail {

std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  // A bare "6000" or "123456789012345680000" would read back as a TOML integer (or overflow one).
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

std::string exact_decimal(double target, double guess,
                          const std::function<double(double)>& convert) {
  if (!std::isfinite(guess)) return shortest(guess);
  // The decimal that converts exactly is guess or one of its nearest neighbours: convert is a
  // multiplication, which moves a value by at most a few units in the last place.
  constexpr int neighbours = 8;
  std::vector<double> candidates{guess};
  double up = guess, down = guess;
  for (int i = 0; i < neighbours; ++i) {
    up = std::nextafter(up, std::numeric_limits<double>::infinity());
    down = std::nextafter(down, -std::numeric_limits<double>::infinity());
    candidates.push_back(up);
    candidates.push_back(down);
  }
  for (int digits = 1; digits <= std::numeric_limits<double>::max_digits10; ++digits) {
    for (const double c : candidates) {
      char buf[64];
      const auto w = std::to_chars(buf, buf + sizeof buf, c, std::chars_format::general, digits);
      double d = 0;
      const auto r = std::from_chars(buf, w.ptr, d);
      if (r.ec == std::errc{} && convert(d) == target) return shortest(d);
    }
  }
  return shortest(guess);
}

std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (c < 0x20 || c == 0x7F) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04X", static_cast<unsigned>(c));
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

}  // namespace plans::config::detail
