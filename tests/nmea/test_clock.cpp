#include "bridges/nmea/clock.hpp"

#include <gtest/gtest.h>

#include "bridges/nmea/parser.hpp"

namespace plans::nmea {
namespace {

Sentence gga(double tod) {
  Gga g;
  g.time_of_day_s = tod;
  return {"GP", g};
}
Sentence rmc(double tod, std::optional<Date> date) {
  Rmc r;
  r.time_of_day_s = tod;
  r.date = date;
  return {"GP", r};
}
Sentence zda(double tod, Date date) {
  Zda z;
  z.time_of_day_s = tod;
  z.date = date;
  return {"GP", z};
}

TEST(UnixTime, KnownInstants) {
  EXPECT_EQ(unix_time_s({1970, 1, 1}, 0), 0.0);
  EXPECT_EQ(unix_time_s({2007, 12, 23}, 19 * 3600 + 32 * 60 + 21), 1198438341.0);
  EXPECT_EQ(unix_time_s({2000, 2, 29}, 43200), 951825600.0);
  EXPECT_EQ(unix_time_s({2016, 12, 31}, 86399), 1483228799.0);
  EXPECT_EQ(unix_time_s({2024, 12, 31}, 0.25), 1735603200.25);
  EXPECT_EQ(unix_time_s({2016, 12, 31}, 86400.5), 1483228800.5);  // leap second: into the next day
}

TEST(UnixTime, DateOf) {
  EXPECT_EQ(date_of(0), (Date{1970, 1, 1}));
  EXPECT_EQ(date_of(1198438341), (Date{2007, 12, 23}));
  EXPECT_EQ(date_of(1483228799.9), (Date{2016, 12, 31}));
  EXPECT_EQ(date_of(1483228800.0), (Date{2017, 1, 1}));
  EXPECT_EQ(date_of(-1), (Date{1969, 12, 31}));
}

TEST(Iso8601, FormatAndRounding) {
  EXPECT_EQ(iso8601(1198438341.0), "2007-12-23T19:32:21.000Z");
  EXPECT_EQ(iso8601(1198438341.25, 2), "2007-12-23T19:32:21.25Z");
  EXPECT_EQ(iso8601(1198438341.25, 0), "2007-12-23T19:32:21Z");
  EXPECT_EQ(iso8601(0.0005), "1970-01-01T00:00:00.001Z");  // half up
  EXPECT_EQ(iso8601(1483228799.9996), "2017-01-01T00:00:00.000Z");  // carries into the next year
  EXPECT_EQ(iso8601(951825600.123456789, 9), "2000-02-29T12:00:00.123456836Z");  // double's resolution
  EXPECT_EQ(iso8601(-0.5, 1), "1969-12-31T23:59:59.5Z");
  EXPECT_EQ(iso8601(1.0, 12), "1970-01-01T00:00:01.000000000Z");  // at most 9 digits
}

TEST(DateTracker, NoDateNoFullTime) {
  DateTracker t;
  EXPECT_FALSE(t.update(gga(100)));
  EXPECT_FALSE(t.resolve(100));
  EXPECT_FALSE(t.date());
  EXPECT_FALSE(t.update(rmc(100, std::nullopt)));  // an RMC with an empty date teaches nothing
  EXPECT_FALSE(t.update({"GP", Vtg{}}));
}

TEST(DateTracker, RmcDateServesLaterGga) {
  DateTracker t;
  const Date d{2007, 12, 23};
  EXPECT_EQ(t.update(rmc(70341, d)), unix_time_s(d, 70341));
  EXPECT_EQ(t.update(gga(70342)), unix_time_s(d, 70342));
  EXPECT_EQ(t.date(), d);
  EXPECT_FALSE(t.update({"GP", Gsa{}}));  // no time of day
}

TEST(DateTracker, ZdaDateReplacesTheOldOne) {
  DateTracker t;
  t.update(rmc(3600, Date{2020, 1, 1}));
  EXPECT_EQ(t.update(zda(7200, Date{2021, 6, 30})), unix_time_s({2021, 6, 30}, 7200));
  EXPECT_EQ(t.update(gga(7201)), unix_time_s({2021, 6, 30}, 7201));
}

TEST(DateTracker, MidnightRolloverMovesToTheNextDay) {
  DateTracker t;
  t.update(rmc(86399.5, Date{2024, 12, 31}));
  EXPECT_EQ(t.update(gga(86399.9)), unix_time_s({2024, 12, 31}, 86399.9));
  EXPECT_EQ(t.update(gga(0.2)), unix_time_s({2025, 1, 1}, 0.2));
  EXPECT_EQ(t.date(), (Date{2025, 1, 1}));
  EXPECT_EQ(t.update(gga(1.2)), unix_time_s({2025, 1, 1}, 1.2));
  // And across a leap day.
  DateTracker leap;
  leap.update(zda(86000, Date{2024, 2, 28}));
  EXPECT_EQ(leap.update(gga(10)), unix_time_s({2024, 2, 29}, 10));
  EXPECT_EQ(leap.update(gga(40000)), unix_time_s({2024, 2, 29}, 40000));  // steps under 12 h
  EXPECT_EQ(leap.update(gga(80000)), unix_time_s({2024, 2, 29}, 80000));
  EXPECT_EQ(leap.update(gga(86390)), unix_time_s({2024, 2, 29}, 86390));
  EXPECT_EQ(leap.update(gga(5)), unix_time_s({2024, 3, 1}, 5));
}

TEST(DateTracker, ALateSentenceFromBeforeMidnightKeepsItsDay) {
  DateTracker t;
  t.update(rmc(1.0, Date{2025, 1, 1}));  // just after midnight
  EXPECT_EQ(t.update(gga(86399.0)), unix_time_s({2024, 12, 31}, 86399.0));
  EXPECT_EQ(t.date(), (Date{2025, 1, 1}));  // not moved back
  EXPECT_EQ(t.update(gga(2.0)), unix_time_s({2025, 1, 1}, 2.0));
}

TEST(DateTracker, AStepOfTwelveHoursOrLessIsTheSameDay) {
  DateTracker t;
  t.update(rmc(50000, Date{2025, 3, 10}));
  EXPECT_EQ(t.update(gga(50000 - 43200)), unix_time_s({2025, 3, 10}, 6800));
  EXPECT_EQ(t.update(gga(6800 + 43200)), unix_time_s({2025, 3, 10}, 50000));
  EXPECT_EQ(t.resolve(50000 - 43201), unix_time_s({2025, 3, 11}, 6799));
}

TEST(DateTracker, ProprietarySentencesResolveToo) {
  DateTracker t;
  t.update(rmc(100, Date{2025, 3, 10}));
  Plvh v;
  v.time_of_day_s = 101;
  EXPECT_EQ(t.update({"P", v}), unix_time_s({2025, 3, 10}, 101));
  Pltf f;
  f.time_of_day_s = 50;
  EXPECT_EQ(t.update({"P", f}), unix_time_s({2025, 3, 10}, 50));
}

TEST(DateTracker, FromParsedSentences) {
  DateTracker t;
  const auto r = parse("$GPRMC,235959.00,A,2037.7279,N,08704.0848,W,00.1,201.8,311207,01,W,A*25");
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(iso8601(*t.update(*r.sentence)), "2007-12-31T23:59:59.000Z");
  const auto g = parse("$GPGGA,000000.50,2037.72792,N,08704.08478,W,1,04,1.7,-30.40,M,-13.9,M,,*72");
  ASSERT_TRUE(g.ok()) << g.message;
  EXPECT_EQ(iso8601(*t.update(*g.sentence)), "2008-01-01T00:00:00.500Z");
}

}  // namespace
}  // namespace plans::nmea
