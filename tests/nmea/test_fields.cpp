#include "bridges/nmea/fields.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace plans::nmea::detail {
namespace {

using ::testing::HasSubstr;

Fields make(std::vector<std::string_view> f) { return Fields("XYZ", std::move(f)); }

// The message of the FieldError that `f` throws, or "" if it throws none.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const FieldError& e) {
    return e.what();
  }
  return "";
}

TEST(ParseDecimal, StrictNmeaNumbers) {
  EXPECT_EQ(parse_decimal("12.5"), 12.5);
  EXPECT_EQ(parse_decimal("-0.3"), -0.3);
  EXPECT_EQ(parse_decimal("+7"), 7.0);
  EXPECT_EQ(parse_decimal("007"), 7.0);
  EXPECT_EQ(parse_decimal("12."), 12.0);
  EXPECT_EQ(parse_decimal(".5"), 0.5);
  EXPECT_EQ(parse_decimal("-.5"), -0.5);
  for (const char* bad : {"", ".", "-", "+", "1e3", "12a", "1.2.3", " 1", "1 ", "0x1F", "nan",
                          "inf", "--1", "1-", ",", "1,5"}) {
    EXPECT_FALSE(parse_decimal(bad)) << "'" << bad << "'";
  }
}

TEST(ParseUnsigned, DigitsOnly) {
  EXPECT_EQ(parse_unsigned("0"), 0);
  EXPECT_EQ(parse_unsigned("0042"), 42);
  EXPECT_EQ(parse_unsigned("123456789"), 123456789);
  for (const char* bad : {"", "-1", "+1", "1.0", "12a", "1234567890"}) {
    EXPECT_FALSE(parse_unsigned(bad)) << "'" << bad << "'";
  }
}

TEST(Fields, FieldsAreNumberedFromOneAndMissingOnesAreEmpty) {
  const auto f = make({"a", "", "c"});
  EXPECT_EQ(f.count(), 3u);
  EXPECT_EQ(f.raw(1), "a");
  EXPECT_TRUE(f.empty(2));
  EXPECT_EQ(f.raw(3), "c");
  EXPECT_TRUE(f.empty(4));
  EXPECT_TRUE(f.empty(0));
}

TEST(Fields, NumberChecksFormAndRangeAndNamesTheField) {
  const auto f = make({"49x7.1", "12.5", "", "-3"});
  EXPECT_EQ(error_of([&] { f.number(1, "latitude", 0, 100); }),
            "XYZ field 1 (latitude): '49x7.1' is not a number");
  EXPECT_EQ(f.number(2, "hdop", 0, 100), 12.5);
  EXPECT_FALSE(f.number(3, "hdop", 0, 100));
  EXPECT_EQ(error_of([&] { f.number(4, "speed", 0, 100); }),
            "XYZ field 4 (speed): '-3' is outside [0, 100]");
  EXPECT_EQ(f.number(4, "speed", -3, 0), -3.0);  // the bounds are inclusive
}

TEST(Fields, IntegerAndLetter) {
  const auto f = make({"07", "1.5", "-2", "A", "AB", "x"});
  EXPECT_EQ(f.integer(1, "n", 0, 10), 7);
  EXPECT_THAT(error_of([&] { f.integer(2, "satellites", 0, 99); }), HasSubstr("'1.5' is not an integer"));
  EXPECT_EQ(f.integer(3, "zone", -13, 13), -2);
  EXPECT_THAT(error_of([&] { f.integer(1, "quality", 0, 5); }),
              HasSubstr("field 1 (quality): '07' is outside [0, 5]"));
  EXPECT_EQ(f.letter(4, "status", "AV"), 'A');
  EXPECT_FALSE(f.letter(7, "status", "AV"));
  EXPECT_EQ(error_of([&] { f.letter(5, "status", "AV"); }),
            "XYZ field 5 (status): 'AB' is not one of A, V");
  EXPECT_EQ(error_of([&] { f.letter(6, "status", "AV"); }),
            "XYZ field 6 (status): 'x' is not one of A, V");
}

TEST(Fields, UnitMustBeTheLetterOrEmpty) {
  const auto f = make({"M", "", "F"});
  EXPECT_NO_THROW(f.unit(1, "altitude unit", 'M'));
  EXPECT_NO_THROW(f.unit(2, "altitude unit", 'M'));
  EXPECT_EQ(error_of([&] { f.unit(3, "altitude unit", 'M'); }),
            "XYZ field 3 (altitude unit): 'F' is not the unit M");
}

TEST(Fields, TimeOfDay) {
  const auto f = make({"193221.00", "000000", "235959.999", "235960.5", "123456.", "240000",
                       "126000", "123460.1", "12345", "1234567", "12:34:56", "123456.x"});
  EXPECT_DOUBLE_EQ(*f.time_of_day(1, "t"), 19 * 3600 + 32 * 60 + 21);
  EXPECT_DOUBLE_EQ(*f.time_of_day(2, "t"), 0.0);
  EXPECT_DOUBLE_EQ(*f.time_of_day(3, "t"), 86399.999);
  EXPECT_DOUBLE_EQ(*f.time_of_day(4, "t"), 86400.5);  // a leap second
  EXPECT_DOUBLE_EQ(*f.time_of_day(5, "t"), 12 * 3600 + 34 * 60 + 56);
  EXPECT_FALSE(f.time_of_day(13, "t"));
  EXPECT_EQ(error_of([&] { f.time_of_day(6, "UTC time"); }),
            "XYZ field 6 (UTC time): '240000' is not a time of day");
  EXPECT_THAT(error_of([&] { f.time_of_day(7, "t"); }), HasSubstr("not a time of day"));
  EXPECT_THAT(error_of([&] { f.time_of_day(8, "t"); }), HasSubstr("not a time of day"));
  for (std::size_t i : {9, 10, 11, 12}) {
    EXPECT_THAT(error_of([&] { f.time_of_day(i, "t"); }), HasSubstr("is not hhmmss.ss")) << i;
  }
}

TEST(Fields, LatitudeAndLongitudeWithTheirHemispheres) {
  const auto f = make({"2037.72792", "N", "08704.08478", "W", "4916.45", "S", "00000.0000", "E"});
  EXPECT_NEAR(*f.latitude(1), 20 + 37.72792 / 60, 1e-12);
  EXPECT_NEAR(*f.longitude(3), -(87 + 4.08478 / 60), 1e-12);
  EXPECT_NEAR(*f.latitude(5), -(49 + 16.45 / 60), 1e-12);
  EXPECT_EQ(*f.longitude(7), 0.0);
}

TEST(Fields, LatitudeEdges) {
  EXPECT_EQ(*make({"9000.0000", "N"}).latitude(1), 90.0);
  EXPECT_EQ(*make({"9000.0000", "S"}).latitude(1), -90.0);
  EXPECT_EQ(*make({"18000.0000", "W"}).longitude(1), -180.0);
  EXPECT_EQ(*make({"4807", "N"}).latitude(1), 48 + 7.0 / 60);  // no decimals
  EXPECT_FALSE(make({"", ""}).latitude(1));
  EXPECT_FALSE(make({"", "N"}).latitude(1));  // a hemisphere alone is no position
  EXPECT_FALSE(make({}).latitude(1));
  EXPECT_EQ(error_of([] { make({"9000.0001", "N"}).latitude(1); }),
            "XYZ field 1 (latitude): '9000.0001' is beyond 90°");
  EXPECT_EQ(error_of([] { make({"18000.1", "E"}).longitude(1); }),
            "XYZ field 1 (longitude): '18000.1' is beyond 180°");
  EXPECT_EQ(error_of([] { make({"8960.0000", "N"}).latitude(1); }),
            "XYZ field 1 (latitude): '8960.0000' has minutes >= 60");
  EXPECT_EQ(error_of([] { make({"49x7.1", "N"}).latitude(1); }),
            "XYZ field 1 (latitude): '49x7.1' is not ddmm.mmmm");
  EXPECT_EQ(error_of([] { make({"-4807.1", "N"}).latitude(1); }),
            "XYZ field 1 (latitude): '-4807.1' is not ddmm.mmmm");
  EXPECT_EQ(error_of([] { make({"12", "N"}).latitude(1); }),
            "XYZ field 1 (latitude): '12' is not ddmm.mmmm");
  EXPECT_EQ(error_of([] { make({"123456.7", "E"}).longitude(1); }),
            "XYZ field 1 (longitude): '123456.7' is not dddmm.mmmm");
  EXPECT_EQ(error_of([] { make({"4807.1", ""}).latitude(1); }),
            "XYZ field 2 (latitude hemisphere): empty, expected N or S");
  EXPECT_EQ(error_of([] { make({"4807.1", "E"}).latitude(1); }),
            "XYZ field 2 (latitude hemisphere): 'E' is not one of N, S");
  EXPECT_EQ(error_of([] { make({"", "X"}).longitude(1); }),
            "XYZ field 2 (longitude hemisphere): 'X' is not one of E, W");
}

TEST(Fields, DdmmyyReadsTheYearAs1980To2079) {
  EXPECT_EQ(*make({"231207"}).ddmmyy(1, "date"), (Date{2007, 12, 23}));
  EXPECT_EQ(*make({"010180"}).ddmmyy(1, "date"), (Date{1980, 1, 1}));
  EXPECT_EQ(*make({"311279"}).ddmmyy(1, "date"), (Date{2079, 12, 31}));
  EXPECT_EQ(*make({"290200"}).ddmmyy(1, "date"), (Date{2000, 2, 29}));  // 2000 was a leap year
  EXPECT_FALSE(make({""}).ddmmyy(1, "date"));
  EXPECT_EQ(error_of([] { make({"290299"}).ddmmyy(1, "date"); }),
            "XYZ field 1 (date): '290299' is not a calendar date");
  EXPECT_THAT(error_of([] { make({"311124"}).ddmmyy(1, "date"); }), HasSubstr("not a calendar date"));
  EXPECT_THAT(error_of([] { make({"001224"}).ddmmyy(1, "date"); }), HasSubstr("not a calendar date"));
  EXPECT_THAT(error_of([] { make({"011324"}).ddmmyy(1, "date"); }), HasSubstr("not a calendar date"));
  EXPECT_THAT(error_of([] { make({"1212"}).ddmmyy(1, "date"); }), HasSubstr("'1212' is not ddmmyy"));
  EXPECT_THAT(error_of([] { make({"12122a"}).ddmmyy(1, "date"); }), HasSubstr("is not ddmmyy"));
}

TEST(Fields, RequiredNamesWhatWasExpected) {
  const auto f = make({""});
  EXPECT_EQ(error_of([&] { f.required(f.time_of_day(1, "UTC time"), 1, "UTC time", "hhmmss.ss"); }),
            "XYZ field 1 (UTC time): empty, expected hhmmss.ss");
}

TEST(Fields, NonPrintableBytesAreEscapedInMessages) {
  const std::string odd = std::string("1") + '\x01' + "2";
  const auto f = make({odd});
  EXPECT_EQ(error_of([&] { f.number(1, "x", 0, 1); }), "XYZ field 1 (x): '1\\x012' is not a number");
}

}  // namespace
}  // namespace plans::nmea::detail
