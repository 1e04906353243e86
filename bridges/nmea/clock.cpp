#include "bridges/nmea/clock.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>

namespace plans::nmea {

namespace {

constexpr double kDay_s = 86400.0;
constexpr double kHalfDay_s = 43200.0;

std::chrono::sys_days days_of(const Date& d) {
  return std::chrono::sys_days{std::chrono::year{d.year} / std::chrono::month{static_cast<unsigned>(d.month)} /
                               std::chrono::day{static_cast<unsigned>(d.day)}};
}

Date from_days(std::chrono::sys_days days) {
  const std::chrono::year_month_day ymd{days};
  return Date{static_cast<int>(ymd.year()), static_cast<int>(static_cast<unsigned>(ymd.month())),
              static_cast<int>(static_cast<unsigned>(ymd.day()))};
}

Date add_days(const Date& d, int n) { return from_days(days_of(d) + std::chrono::days{n}); }

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && (a < 0) != (b < 0)) ? q - 1 : q;
}

}  // namespace

double unix_time_s(const Date& date, double time_of_day_s) {
  const auto days = days_of(date).time_since_epoch().count();
  return static_cast<double>(days) * kDay_s + time_of_day_s;
}

Date date_of(double unix_time_s) {
  const auto days = static_cast<int>(std::floor(unix_time_s / kDay_s));
  return from_days(std::chrono::sys_days{std::chrono::days{days}});
}

std::string iso8601(double unix_time_s, int decimals) {
  if (decimals < 0) decimals = 0;
  if (decimals > 9) decimals = 9;
  std::int64_t scale = 1;
  for (int i = 0; i < decimals; ++i) scale *= 10;
  // Whole seconds first: x − floor(x) is exact, so the fraction keeps every digit the double has.
  const double whole = std::floor(unix_time_s);
  auto seconds = static_cast<std::int64_t>(whole);
  auto fraction = static_cast<std::int64_t>(std::llround((unix_time_s - whole) * static_cast<double>(scale)));
  if (fraction >= scale) {
    fraction -= scale;
    ++seconds;
  }
  const std::int64_t days = floor_div(seconds, 86400);
  const std::int64_t sod = seconds - days * 86400;
  const Date d = from_days(std::chrono::sys_days{std::chrono::days{days}});
  char buf[128];
  if (decimals == 0) {
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02dZ", d.year, d.month, d.day,
                  static_cast<int>(sod / 3600), static_cast<int>(sod / 60 % 60),
                  static_cast<int>(sod % 60));
  } else {
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%0*lldZ", d.year, d.month, d.day,
                  static_cast<int>(sod / 3600), static_cast<int>(sod / 60 % 60),
                  static_cast<int>(sod % 60), decimals, static_cast<long long>(fraction));
  }
  return buf;
}

std::optional<double> DateTracker::resolve(double time_of_day_s) const {
  if (!date_) return std::nullopt;
  const double step = time_of_day_s - last_time_of_day_s_;
  int shift = 0;
  if (step < -kHalfDay_s) shift = 1;
  if (step > kHalfDay_s) shift = -1;
  return unix_time_s(shift == 0 ? *date_ : add_days(*date_, shift), time_of_day_s);
}

std::optional<double> DateTracker::update(const Sentence& sentence) {
  const auto tod = time_of_day_s(sentence.payload);
  if (!tod) return std::nullopt;
  std::optional<Date> dated;
  if (const auto* rmc = std::get_if<Rmc>(&sentence.payload)) dated = rmc->date;
  if (const auto* zda = std::get_if<Zda>(&sentence.payload)) dated = zda->date;
  if (dated) {
    date_ = dated;
    last_time_of_day_s_ = *tod;
    return unix_time_s(*dated, *tod);
  }
  const auto t = resolve(*tod);
  if (!t) return std::nullopt;
  if (*tod - last_time_of_day_s_ >= -kHalfDay_s) {
    if (*tod - last_time_of_day_s_ <= kHalfDay_s) last_time_of_day_s_ = *tod;  // same day
  } else {
    date_ = add_days(*date_, 1);  // past midnight
    last_time_of_day_s_ = *tod;
  }
  return t;
}

}  // namespace plans::nmea
