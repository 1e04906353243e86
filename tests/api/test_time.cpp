#include "api/time.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace plans::api {
namespace {

using namespace std::chrono_literals;
using std::chrono::sys_days;
using std::chrono::year;

bus::UtcTime utc(int y, int m, int d, std::chrono::microseconds since_midnight = 0us) {
  return bus::UtcTime{sys_days{year{y} / m / d}} +
         since_midnight;
}

TEST(FormatUtc, MillisecondsWithZ) {
  EXPECT_EQ(format_utc(utc(2026, 1, 2, 3h + 4min + 5s + 678901us)), "2026-01-02T03:04:05.678Z");
  EXPECT_EQ(format_utc(utc(1970, 1, 1)), "1970-01-01T00:00:00.000Z");
}

TEST(FormatUtc, TruncatesSoATimeNeverRollsIntoTheNextDay) {
  // 23:59:59.999999 on New Year's Eve: rounding would print 2027-01-01T00:00:00.000Z.
  const auto t = utc(2026, 12, 31, 23h + 59min + 59s + 999999us);
  EXPECT_EQ(format_utc(t), "2026-12-31T23:59:59.999Z");
  EXPECT_EQ(format_utc(t, 0), "2026-12-31T23:59:59Z");
  EXPECT_EQ(format_utc(t, 6), "2026-12-31T23:59:59.999999Z");
  EXPECT_EQ(format_utc(utc(2024, 2, 29, 12h + 7us), 6), "2024-02-29T12:00:00.000007Z");
}

TEST(FormatUtc, BeforeTheEpoch) {
  EXPECT_EQ(format_utc(utc(1969, 12, 31, 23h + 59min + 59s + 500000us)),
            "1969-12-31T23:59:59.500Z");
}

TEST(ParseUtc, AcceptsRfc3339Forms) {
  const auto t = utc(2026, 1, 2, 3h + 4min + 5s);
  EXPECT_EQ(parse_utc("2026-01-02T03:04:05Z"), t);
  EXPECT_EQ(parse_utc("2026-01-02t03:04:05z"), t);
  EXPECT_EQ(parse_utc("2026-01-02 03:04:05Z"), t);
  EXPECT_EQ(parse_utc("2026-01-02T04:04:05+01:00"), t);
  EXPECT_EQ(parse_utc("2026-01-02T04:04:05+0100"), t);
  EXPECT_EQ(parse_utc("2026-01-01T21:34:05-05:30"), t);
  // An unescaped '+' in a query string is decoded as a space.
  EXPECT_EQ(parse_utc("2026-01-02T04:04:05 01:00"), t);
  EXPECT_EQ(parse_utc("2026-01-02T03:04:05.5Z"), t + 500000us);
  EXPECT_EQ(parse_utc("2026-01-02T03:04:05.123456789Z"), t + 123456us);
  EXPECT_EQ(parse_utc("2026-01-02"), utc(2026, 1, 2));
  EXPECT_EQ(parse_utc("2024-02-29T00:00:00Z"), utc(2024, 2, 29));
}

TEST(ParseUtc, RoundTripsWhatFormatWrites) {
  for (const auto t : {utc(2026, 1, 2, 3h + 4min + 5s + 678901us), utc(1999, 12, 31, 86399999999us),
                       utc(2100, 3, 1, 1us)}) {
    EXPECT_EQ(parse_utc(format_utc(t, 6)), t) << format_utc(t, 6);
  }
}

TEST(ParseUtc, RejectsWhatIsNotAnUnambiguousTime) {
  const std::vector<std::string> bad = {
      "",
      "yesterday",
      "2026-01-02T03:04:05",          // no zone: whose local time?
      "2026-02-30T00:00:00Z",         // no such day
      "2025-02-29",                   // not a leap year
      "2026-13-01T00:00:00Z",
      "2026-01-02T24:00:00Z",
      "2026-01-02T23:60:00Z",
      "2026-01-02T23:59:60Z",         // leap second: not representable in sys_time
      "2026-1-2T03:04:05Z",
      "2026-01-02T03:04Z",
      "2026-01-02T03:04:05.Z",
      "2026-01-02T03:04:05Zjunk",
      "2026-01-02T03:04:05+01",
      "2026-01-02T03:04:05+25:00",
      "2026-01-02T03:04:05X",
      "2026-01-02junk",
      "1767323045",                   // a Unix time is not ISO 8601
  };
  for (const auto& s : bad) EXPECT_FALSE(parse_utc(s).has_value()) << "'" << s << "'";
}

}  // namespace
}  // namespace plans::api
