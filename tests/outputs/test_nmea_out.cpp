// outputs/nmea_out: talker IN, the six sentences, checksums, hemispheres, rounding, the poles, the
// antimeridian, dead reckoning vs GNSS, and what is sent without a fix. Read back with our own
// parser (bridges/nmea); the system test decodes them with gpsd's gpsdecode.
#include <gtest/gtest.h>

#include "bridges/nmea/checksum.hpp"
#include "bridges/nmea/parser.hpp"
#include "outputs/nmea_out.hpp"
#include "tests/outputs/snapshot_fixture.hpp"

namespace plans::outputs {
namespace {

using test::navigating;

std::vector<std::string> sentences_of(const bus::Snapshot& s) { return nmea_sentences(output_fix(&s)); }

template <class T>
T payload(const std::string& sentence) {
  const nmea::ParseResult r = nmea::parse(sentence);
  EXPECT_TRUE(r.ok()) << sentence << ": " << r.message;
  EXPECT_TRUE(r.checksum_present);
  EXPECT_EQ(r.sentence->talker, "IN");
  return std::get<T>(r.sentence->payload);
}

// The field list of a sentence, without $ and checksum.
std::vector<std::string> fields(const std::string& s) {
  std::vector<std::string> out;
  const std::string body = s.substr(1, s.find('*') - 1);
  std::size_t at = 0;
  for (;;) {
    const auto comma = body.find(',', at);
    out.push_back(body.substr(at, comma - at));
    if (comma == std::string::npos) return out;
    at = comma + 1;
  }
}

TEST(NmeaOut, SixSentencesOfTalkerInWithChecksums) {
  const auto all = sentences_of(navigating(69.65, 18.95));
  ASSERT_EQ(all.size(), 6u);
  const char* types[] = {"INGGA", "INRMC", "INHDT", "INVTG", "INGST", "INZDA"};
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].substr(1, 5), types[i]) << all[i];
    const auto star = all[i].find('*');
    ASSERT_NE(star, std::string::npos);
    EXPECT_EQ(all[i], nmea::with_checksum(all[i].substr(1, star - 1))) << "checksum of " << all[i];
  }
}

TEST(NmeaOut, GgaAndRmcCarryThePosition) {
  const auto all = sentences_of(navigating(69.65, 18.95, 90, 10));
  const auto gga = payload<nmea::Gga>(all[0]);
  EXPECT_NEAR(*gga.lat_deg, 69.65, 1e-7);
  EXPECT_NEAR(*gga.lon_deg, 18.95, 1e-7);
  EXPECT_EQ(*gga.fix_quality, 1);
  EXPECT_NEAR(*gga.alt_msl_m, 123.4, 0.005);
  EXPECT_NEAR(*gga.time_of_day_s, 10 * 3600 + 11 * 60 + 12.35, 0.006);
  EXPECT_FALSE(gga.satellites);
  const auto rmc = payload<nmea::Rmc>(all[1]);
  EXPECT_TRUE(*rmc.valid);
  EXPECT_EQ(*rmc.mode, 'A');
  EXPECT_NEAR(*rmc.speed_mps, 10, 0.001);
  EXPECT_NEAR(*rmc.track_deg, 90, 0.005);
  EXPECT_EQ(*rmc.date, (nmea::Date{2026, 12, 18}));
  EXPECT_EQ(fields(all[2]), (std::vector<std::string>{"INHDT", "90.00", "T"}));
  const auto vtg = payload<nmea::Vtg>(all[3]);
  EXPECT_NEAR(*vtg.speed_mps, 10, 0.001);
  EXPECT_EQ(*vtg.mode, 'A');
  const auto gst = payload<nmea::Gst>(all[4]);
  EXPECT_NEAR(*gst.sigma_lat_m, 3, 1e-3);
  EXPECT_NEAR(*gst.sigma_lon_m, 4, 1e-3);
  EXPECT_NEAR(*gst.sigma_alt_m, 5, 1e-3);
  EXPECT_FALSE(gst.rms_m);
  const auto zda = payload<nmea::Zda>(all[5]);
  EXPECT_EQ(*zda.date, (nmea::Date{2026, 12, 18}));
  EXPECT_EQ(*zda.zone_hours, 0);
}

TEST(NmeaOut, DeadReckoningIsQualitySixAndModeE) {
  bus::Snapshot s = navigating(69.65, 18.95);
  s.last_gnss_fix_age_s = 61;
  const auto all = sentences_of(s);
  EXPECT_EQ(*payload<nmea::Gga>(all[0]).fix_quality, 6);
  EXPECT_EQ(*payload<nmea::Rmc>(all[1]).mode, 'E');
  EXPECT_TRUE(*payload<nmea::Rmc>(all[1]).valid) << "an estimated position is still a position";
  EXPECT_EQ(*payload<nmea::Vtg>(all[3]).mode, 'E');
}

TEST(NmeaOut, HemispheresAndRounding) {
  // South and west: the letters, never a minus sign; 0.000001 minute rounds into the degree.
  auto all = sentences_of(navigating(-33.5 - 1e-9, -70.25));
  auto f = fields(all[0]);
  EXPECT_EQ(f[2], "3330.00000");
  EXPECT_EQ(f[3], "S");
  EXPECT_EQ(f[4], "07015.00000");
  EXPECT_EQ(f[5], "W");
  all = sentences_of(navigating(59.99999999999, 10.9999999999));  // 59°59.9999999' rounds up to 60°
  f = fields(all[0]);
  EXPECT_EQ(f[2], "6000.00000");
  EXPECT_EQ(f[4], "01100.00000");
  // A hair below zero is the equator, written N (no "-0").
  all = sentences_of(navigating(-1e-12, -1e-12));
  f = fields(all[0]);
  EXPECT_EQ(f[2], "0000.00000");
  EXPECT_EQ(f[3], "N");
  EXPECT_EQ(f[5], "E");
}

TEST(NmeaOut, ThePolesAndTheAntimeridian) {
  for (const double lat : {90.0, -90.0}) {
    const auto all = sentences_of(navigating(lat, 0));
    ASSERT_EQ(all.size(), 6u) << lat;
    const auto f = fields(all[0]);
    EXPECT_EQ(f[2], "9000.00000");
    EXPECT_EQ(f[3], lat > 0 ? "N" : "S");
  }
  for (const double lon : {180.0, -180.0, 179.999999999, -179.999999999}) {
    const auto all = sentences_of(navigating(10, lon));
    ASSERT_EQ(all.size(), 6u) << lon;
    const auto f = fields(all[0]);
    EXPECT_EQ(f[4], "18000.00000") << lon;
    const auto gga = payload<nmea::Gga>(all[0]);
    EXPECT_NEAR(std::abs(*gga.lon_deg), 180, 1e-7);
  }
}

TEST(NmeaOut, DirectionsNeverRead360) {
  EXPECT_EQ(direction_for_nmea(359.996), 0.0);
  EXPECT_EQ(direction_for_nmea(359.994), 359.994);
  EXPECT_EQ(direction_for_nmea(-90), 270);
  EXPECT_EQ(encode_hdt(359.999), nmea::with_checksum("INHDT,0.00,T"));
  const auto all = sentences_of(navigating(60, 10, 359.999, 0));
  EXPECT_EQ(fields(all[1])[8], "0.00") << all[1];
}

TEST(NmeaOut, WithoutAFixOnlyTimeAndNoPosition) {
  bus::Snapshot s = navigating(60, 10);
  s.initialised = false;
  const auto all = sentences_of(s);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].substr(1, 5), "INGGA");
  EXPECT_EQ(*payload<nmea::Gga>(all[0]).fix_quality, 0);
  EXPECT_FALSE(payload<nmea::Gga>(all[0]).lat_deg);
  EXPECT_FALSE(*payload<nmea::Rmc>(all[1]).valid);
  EXPECT_EQ(*payload<nmea::Rmc>(all[1]).mode, 'N');
  EXPECT_EQ(all[2].substr(1, 5), "INZDA");
  s.time.reset();
  EXPECT_TRUE(sentences_of(s).empty());
  EXPECT_TRUE(nmea_sentences(output_fix(nullptr)).empty());
}

TEST(NmeaOut, UnknownValuesAreEmptyFields) {
  bus::Snapshot s = navigating(60, 10);
  s.solution.position.height_m = std::nan("");
  s.solution.sigma_north_m = std::numeric_limits<double>::infinity();
  const auto all = sentences_of(s);
  ASSERT_EQ(all.size(), 6u);
  EXPECT_FALSE(payload<nmea::Gga>(all[0]).alt_msl_m);
  EXPECT_FALSE(payload<nmea::Gst>(all[4]).sigma_lat_m);
  EXPECT_TRUE(payload<nmea::Gst>(all[4]).sigma_lon_m);
}

TEST(NmeaOut, MidnightCarriesTheDate) {
  bus::Snapshot s = navigating(60, 10);
  s.time = test::utc(2026, 12, 31, 23, 59, 59.999);
  const auto all = sentences_of(s);
  EXPECT_EQ(fields(all[0])[1], "000000.00");
  EXPECT_EQ(*payload<nmea::Rmc>(all[1]).date, (nmea::Date{2027, 1, 1}));
  EXPECT_EQ(*payload<nmea::Zda>(all[5]).date, (nmea::Date{2027, 1, 1}));
}

}  // namespace
}  // namespace plans::outputs
