#include "bridges/nmea/fields.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace plans::nmea::detail {

namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

bool all_digits(std::string_view s) {
  for (char c : s) {
    if (!is_digit(c)) return false;
  }
  return !s.empty();
}

// "12.5" → 12.5 for a string already known to be digits, at most one '.', and a digit somewhere.
double to_double(std::string_view s) {
  double v = 0;
  std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::fixed);
  return v;
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

std::optional<double> parse_decimal(std::string_view text) {
  std::string_view s = text;
  bool negative = false;
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
    negative = s[0] == '-';
    s.remove_prefix(1);
  }
  bool digit = false, point = false;
  for (char c : s) {
    if (is_digit(c)) {
      digit = true;
    } else if (c == '.' && !point) {
      point = true;
    } else {
      return std::nullopt;
    }
  }
  if (!digit) return std::nullopt;
  // from_chars wants a digit before the point ("12." and ".5" are fine for it, "." is not).
  const double v = to_double(s);
  return negative ? -v : v;
}

std::optional<long> parse_unsigned(std::string_view text) {
  if (!all_digits(text) || text.size() > 9) return std::nullopt;
  long v = 0;
  std::from_chars(text.data(), text.data() + text.size(), v);
  return v;
}

Fields::Fields(std::string_view type, std::vector<std::string_view> fields)
    : type_(type), fields_(std::move(fields)) {}

std::string_view Fields::raw(std::size_t i) const {
  return i >= 1 && i <= fields_.size() ? fields_[i - 1] : std::string_view{};
}

std::string Fields::quoted(std::size_t i) const {
  std::string out = "'";
  for (char c : raw(i)) {
    if (c >= 0x20 && c < 0x7f) {
      out += c;
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += buf;
    }
  }
  return out + "'";
}

void Fields::fail(std::size_t i, std::string_view what, const std::string& problem) const {
  throw FieldError(type_ + " field " + std::to_string(i) + " (" + std::string(what) + "): " + problem);
}

std::optional<double> Fields::number(std::size_t i, std::string_view what, double lo,
                                     double hi) const {
  if (empty(i)) return std::nullopt;
  const auto v = parse_decimal(raw(i));
  if (!v) fail(i, what, quoted(i) + " is not a number");
  if (*v < lo || *v > hi) {
    fail(i, what, quoted(i) + " is outside [" + number_text(lo) + ", " + number_text(hi) + "]");
  }
  return v;
}

std::optional<int> Fields::integer(std::size_t i, std::string_view what, int lo, int hi) const {
  if (empty(i)) return std::nullopt;
  std::string_view s = raw(i);
  const bool negative = s[0] == '-';
  if (s[0] == '-' || s[0] == '+') s.remove_prefix(1);
  const auto v = parse_unsigned(s);
  if (!v) fail(i, what, quoted(i) + " is not an integer");
  const long value = negative ? -*v : *v;
  if (value < lo || value > hi) {
    fail(i, what, quoted(i) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return static_cast<int>(value);
}

std::optional<char> Fields::letter(std::size_t i, std::string_view what,
                                   std::string_view allowed) const {
  if (empty(i)) return std::nullopt;
  const std::string_view s = raw(i);
  if (s.size() != 1 || allowed.find(s[0]) == std::string_view::npos) {
    std::string expected;
    for (char c : allowed) expected += (expected.empty() ? "" : ", ") + std::string(1, c);
    fail(i, what, quoted(i) + " is not one of " + expected);
  }
  return s[0];
}

void Fields::unit(std::size_t i, std::string_view what, char u) const {
  if (!empty(i) && raw(i) != std::string_view(&u, 1)) {
    fail(i, what, quoted(i) + " is not the unit " + std::string(1, u));
  }
}

std::optional<double> Fields::time_of_day(std::size_t i, std::string_view what) const {
  if (empty(i)) return std::nullopt;
  const std::string_view s = raw(i);
  const bool digits6 = s.size() >= 6 && all_digits(s.substr(0, 6));
  const bool tail_ok =
      digits6 && (s.size() == 6 || (s[6] == '.' && (s.size() == 7 || all_digits(s.substr(7)))));
  if (!tail_ok) fail(i, what, quoted(i) + " is not hhmmss.ss");
  const int hh = (s[0] - '0') * 10 + (s[1] - '0');
  const int mm = (s[2] - '0') * 10 + (s[3] - '0');
  const int ss = (s[4] - '0') * 10 + (s[5] - '0');
  // A leap second is 23:59:60, never another minute's 60th second.
  if (hh > 23 || mm > 59 || ss > 60 || (ss == 60 && (hh != 23 || mm != 59))) fail(i, what, quoted(i) + " is not a time of day");
  const double fraction = s.size() > 7 ? to_double(s.substr(6)) : 0.0;  // ".25" → 0.25
  return hh * 3600.0 + mm * 60.0 + ss + fraction;
}

std::optional<double> Fields::angle(std::size_t i, std::string_view what,
                                    std::string_view hemispheres, int max_deg) const {
  const auto hemi = letter(i + 1, std::string(what) + " hemisphere", hemispheres);
  if (empty(i)) return std::nullopt;
  const std::string_view s = raw(i);
  const auto point = s.find('.');
  const std::string_view whole = s.substr(0, point);
  const std::string_view frac = point == std::string_view::npos ? "" : s.substr(point + 1);
  const std::string expected = max_deg == 90 ? "ddmm.mmmm" : "dddmm.mmmm";
  if (!all_digits(whole) || whole.size() < 3 || whole.size() > 5 ||
      (!frac.empty() && !all_digits(frac))) {
    fail(i, what, quoted(i) + " is not " + expected);
  }
  // Integer minutes first, then the fraction: as exact as the field allows.
  const long dddmm = *parse_unsigned(whole);
  const long deg = dddmm / 100;
  const long min = dddmm % 100;
  const double minutes = static_cast<double>(min) + (frac.empty() ? 0.0 : to_double(s.substr(point)));
  if (min >= 60) fail(i, what, quoted(i) + " has minutes >= 60");
  const double v = static_cast<double>(deg) + minutes / 60.0;
  if (v > max_deg) fail(i, what, quoted(i) + " is beyond " + std::to_string(max_deg) + "°");
  if (!hemi) fail(i + 1, std::string(what) + " hemisphere",
                  "empty, expected " + std::string(1, hemispheres[0]) + " or " +
                      std::string(1, hemispheres[1]));
  return *hemi == hemispheres[0] ? v : -v;
}

std::optional<double> Fields::latitude(std::size_t i) const { return angle(i, "latitude", "NS", 90); }
std::optional<double> Fields::longitude(std::size_t i) const {
  return angle(i, "longitude", "EW", 180);
}

std::optional<Date> Fields::ddmmyy(std::size_t i, std::string_view what) const {
  if (empty(i)) return std::nullopt;
  const std::string_view s = raw(i);
  if (s.size() != 6 || !all_digits(s)) fail(i, what, quoted(i) + " is not ddmmyy");
  const int dd = (s[0] - '0') * 10 + (s[1] - '0');
  const int mo = (s[2] - '0') * 10 + (s[3] - '0');
  const int yy = (s[4] - '0') * 10 + (s[5] - '0');
  const Date d{yy < 80 ? 2000 + yy : 1900 + yy, mo, dd};
  const std::chrono::year_month_day ymd{std::chrono::year{d.year},
                                        std::chrono::month{static_cast<unsigned>(mo)},
                                        std::chrono::day{static_cast<unsigned>(dd)}};
  if (!ymd.ok()) fail(i, what, quoted(i) + " is not a calendar date");
  return d;
}

}  // namespace plans::nmea::detail
