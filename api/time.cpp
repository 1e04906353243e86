#include "api/time.hpp"

#include <cassert>
#include <cstdio>

namespace plans::api {

namespace {

using std::chrono::days;
using std::chrono::microseconds;

// Reads exactly n decimal digits at text[pos...], advancing pos.
std::optional<int> digits(std::string_view text, std::size_t& pos, int n) {
  if (pos + static_cast<std::size_t>(n) > text.size()) return std::nullopt;
  int v = 0;
  for (int i = 0; i < n; ++i) {
    const char c = text[pos++];
    if (c < '0' || c > '9') return std::nullopt;
    v = v * 10 + (c - '0');
  }
  return v;
}

bool take(std::string_view text, std::size_t& pos, char c) {
  if (pos < text.size() && text[pos] == c) {
    ++pos;
    return true;
  }
  return false;
}

}  // namespace

std::string format_utc(bus::UtcTime t, int decimals) {
  assert(decimals >= 0 && decimals <= 6);
  const auto day = std::chrono::floor<days>(t);
  const std::chrono::year_month_day ymd{day};
  const std::chrono::hh_mm_ss<microseconds> hms{t - day};
  char buf[48];
  std::snprintf(buf, sizeof buf, "%04d-%02u-%02uT%02d:%02d:%02d", int(ymd.year()),
                unsigned(ymd.month()), unsigned(ymd.day()), int(hms.hours().count()),
                int(hms.minutes().count()), int(hms.seconds().count()));
  std::string out = buf;
  if (decimals > 0) {
    char frac[8];
    std::snprintf(frac, sizeof frac, "%06lld", static_cast<long long>(hms.subseconds().count()));
    out += '.';
    out.append(frac, static_cast<std::size_t>(decimals));
  }
  out += 'Z';
  return out;
}

std::optional<bus::UtcTime> parse_utc(std::string_view text) {
  std::size_t pos = 0;
  const auto year = digits(text, pos, 4);
  if (!year || !take(text, pos, '-')) return std::nullopt;
  const auto month = digits(text, pos, 2);
  if (!month || !take(text, pos, '-')) return std::nullopt;
  const auto day = digits(text, pos, 2);
  if (!day) return std::nullopt;
  const std::chrono::year_month_day ymd{std::chrono::year{*year},
                                        std::chrono::month{static_cast<unsigned>(*month)},
                                        std::chrono::day{static_cast<unsigned>(*day)}};
  if (!ymd.ok()) return std::nullopt;
  const bus::UtcTime midnight{std::chrono::sys_days{ymd}};
  if (pos == text.size()) return midnight;

  if (!(take(text, pos, 'T') || take(text, pos, 't') || take(text, pos, ' '))) return std::nullopt;
  const auto hour = digits(text, pos, 2);
  if (!hour || !take(text, pos, ':')) return std::nullopt;
  const auto minute = digits(text, pos, 2);
  if (!minute || !take(text, pos, ':')) return std::nullopt;
  const auto second = digits(text, pos, 2);
  if (!second || *hour > 23 || *minute > 59 || *second > 59) return std::nullopt;
  long long micros = 0;
  if (take(text, pos, '.')) {
    int n = 0;
    long long scale = 100000;
    while (pos < text.size() && text[pos] >= '0' && text[pos] <= '9') {
      micros += (text[pos] - '0') * scale;
      scale /= 10;
      ++pos;
      ++n;
    }
    if (n == 0) return std::nullopt;
  }
  auto t = midnight + std::chrono::hours{*hour} + std::chrono::minutes{*minute} +
           std::chrono::seconds{*second} + microseconds{micros};

  if (take(text, pos, 'Z') || take(text, pos, 'z')) return pos == text.size() ? std::optional{t}
                                                                               : std::nullopt;
  if (pos >= text.size()) return std::nullopt;  // no zone
  const char sign = text[pos++];
  if (sign != '+' && sign != '-' && sign != ' ') return std::nullopt;
  const auto off_h = digits(text, pos, 2);
  if (!off_h) return std::nullopt;
  take(text, pos, ':');
  const auto off_m = digits(text, pos, 2);
  if (!off_m || pos != text.size() || *off_h > 23 || *off_m > 59) return std::nullopt;
  const auto offset = std::chrono::hours{*off_h} + std::chrono::minutes{*off_m};
  // Local time = UTC + offset.
  return sign == '-' ? t + offset : t - offset;
}

}  // namespace plans::api
