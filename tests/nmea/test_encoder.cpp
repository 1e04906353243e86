#include "bridges/nmea/encoder.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "bridges/nmea/clock.hpp"
#include "bridges/nmea/framer.hpp"
#include "bridges/nmea/parser.hpp"

namespace plans::nmea {
namespace {

using ::testing::HasSubstr;

constexpr double kKnot = 1852.0 / 3600.0;

Date date_of_days(int days_since_1970) { return date_of(days_since_1970 * 86400.0); }

template <class T>
T reparse(const std::string& line) {
  const auto r = parse(line);
  EXPECT_TRUE(r.ok()) << line << ": " << r.message;
  EXPECT_TRUE(r.checksum_present);
  if (!r.ok()) return T{};
  const T* p = std::get_if<T>(&r.sentence->payload);
  EXPECT_TRUE(p) << line;
  return p ? *p : T{};
}

// Within half the printed resolution (plus the rounding of the decimal → double conversions).
void near(std::optional<double> got, std::optional<double> want, double resolution, const char* what) {
  ASSERT_EQ(got.has_value(), want.has_value()) << what;
  if (want) {
    EXPECT_LE(std::abs(*got - *want), resolution / 2 * (1 + 1e-9) + 1e-12 * std::abs(*want)) << what;
  }
}

TEST(Encode, GgaExactly) {
  Gga g;
  g.time_of_day_s = 19 * 3600 + 32 * 60 + 21;
  g.lat_deg = 20 + 37.72792 / 60;
  g.lon_deg = -(87 + 4.08478 / 60);
  g.fix_quality = 1;
  g.satellites = 4;
  g.hdop = 1.7;
  g.alt_msl_m = -30.4;
  g.geoid_sep_m = -13.9;
  EXPECT_EQ(encode(g), "$GPGGA,193221.00,2037.72792,N,08704.08478,W,1,04,1.70,-30.40,M,-13.90,M,,*7D");
  EXPECT_EQ(encode(Gga{}, "GN"), "$GNGGA,,,,,,,,,,,,,,*48");  // 14 empty fields, as a receiver without a fix
}

TEST(Encode, RmcVtgGstGsaZdaExactly) {
  Rmc r;
  r.time_of_day_s = 19 * 3600 + 32 * 60 + 21;
  r.valid = true;
  r.lat_deg = 20 + 37.7279 / 60;
  r.lon_deg = -(87 + 4.0848 / 60);
  r.speed_mps = 0.1 * kKnot;
  r.track_deg = 201.8;
  r.date = Date{2007, 12, 23};
  r.magvar_deg = -1.0;
  r.mode = 'A';
  EXPECT_EQ(encode(r), "$GPRMC,193221.00,A,2037.72790,N,08704.08480,W,0.100,201.80,231207,1.0,W,A*03");
  EXPECT_EQ(encode(Rmc{}), "$GPRMC,,,,,,,,,,,*67");  // NMEA 2.0 length without a mode

  Vtg v;
  v.track_deg = 230.5;
  v.track_mag_deg = 229.1;
  v.speed_mps = 5.6 * kKnot;
  v.mode = 'A';
  EXPECT_EQ(encode(v), "$GPVTG,230.50,T,229.10,M,5.600,N,10.371,K,A*18");

  Gst s;
  s.time_of_day_s = 18 * 3600 + 21 * 60 + 41;
  s.rms_m = 15.5;
  s.sigma_major_m = 15.3;
  s.sigma_minor_m = 7.2;
  s.orientation_deg = 21.8;
  s.sigma_lat_m = 0.9;
  s.sigma_lon_m = 0.5;
  s.sigma_alt_m = 0.8;
  EXPECT_EQ(encode(s), "$GPGST,182141.00,15.500,15.300,7.200,21.8,0.900,0.500,0.800*64");

  Gsa a;
  a.selection = 'A';
  a.fix_type = 3;
  a.satellite_ids = {10, 28, 9, 13};
  a.pdop = 3.4;
  a.hdop = 1.7;
  a.vdop = 3.0;
  EXPECT_EQ(encode(a), "$GPGSA,A,3,10,28,09,13,,,,,,,,,3.40,1.70,3.00*00");

  Zda z;
  z.time_of_day_s = 9 * 3600 + 47 * 60 + 37;
  z.date = Date{2018, 8, 20};
  z.zone_hours = -1;
  z.zone_minutes = 0;
  EXPECT_EQ(encode(z), "$GPZDA,094737.00,20,08,2018,-01,00*45");
}

TEST(Encode, PlansSentencesInTheContractFormat) {
  Plvh v;
  v.time_of_day_s = 12 * 3600;
  v.vn_mps = 1.0;
  v.ve_mps = -2.0;
  v.alt_msl_m = 100.0;
  EXPECT_EQ(encode(v), "$PPLVH,120000.00,1.000,-2.000,100.00*4E");
  Pltf f;
  f.time_of_day_s = 12 * 3600 + 34 * 60 + 56.5;
  f.lat_deg = 75 + 0.1234 / 60;
  f.lon_deg = -(95 + 0.5678 / 60);
  f.max_elevation_deg = 42.5;
  f.direction = PassDirection::southbound;
  f.side = SubpointSide::east;
  f.sigma_m = 150.0;
  EXPECT_EQ(encode(f), "$PPLTF,123456.50,7500.1234,N,09500.5678,W,42.5,S,E,150.0*50");
  f.sigma_m.reset();
  EXPECT_THAT(encode(f), HasSubstr(",S,E,*"));  // empty = the receiver's default
  EXPECT_EQ(encode(Sentence{"GP", v}), encode(v));  // the talker of a proprietary sentence is P
}

TEST(Encode, TheSentenceOverloadUsesItsTalker) {
  Zda z;
  z.time_of_day_s = 1;
  EXPECT_EQ(encode(Sentence{"GN", z}).substr(0, 6), "$GNZDA");
  EXPECT_EQ(encode(Sentence{"BD", Gsa{}}).substr(0, 6), "$BDGSA");
}

TEST(Encode, RoundingCarriesIntoMinutesDegreesAndDays) {
  Gga g;
  g.lat_deg = 48 + 59.9999996 / 60;  // rounds to 49°00.00000'
  g.lon_deg = -(179 + 59.999999 / 60);
  g.time_of_day_s = 86399.996;  // rounds to 24:00:00.00 = the next day's midnight
  EXPECT_THAT(encode(g), HasSubstr("$GPGGA,000000.00,4900.00000,N,18000.00000,W,"));
  Rmc r;
  r.time_of_day_s = 86399.999;
  r.date = Date{2024, 12, 31};
  EXPECT_THAT(encode(r), HasSubstr("$GPRMC,000000.00,,,,,,,,010125,"));
  Zda z;
  z.time_of_day_s = 86399.999;
  z.date = Date{2024, 2, 28};
  EXPECT_THAT(encode(z), HasSubstr("$GPZDA,000000.00,29,02,2024,"));
  Zda leap;
  leap.time_of_day_s = 86400.25;  // inside a leap second
  leap.date = Date{2016, 12, 31};
  EXPECT_THAT(encode(leap), HasSubstr("$GPZDA,235960.25,31,12,2016,"));
  const auto back = reparse<Zda>(encode(leap));
  EXPECT_DOUBLE_EQ(*back.time_of_day_s, 86400.25);
}

TEST(Encode, NoNegativeZero) {
  Plvh v;
  v.vn_mps = -0.0001;
  v.ve_mps = -0.0;
  v.alt_msl_m = -0.001;
  EXPECT_THAT(encode(v), HasSubstr(",0.000,0.000,0.00*"));
  Gga g;
  g.lat_deg = -1e-9;  // rounds to the equator: N, not S
  EXPECT_THAT(encode(g), HasSubstr(",0000.00000,N,"));
}

TEST(Encode, ValuesASentenceCannotCarryAreErrorsThatNameTheField) {
  const auto message = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  Gga g;
  g.lat_deg = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(message([&] { encode(g); }), "encode GGA: lat_deg is not finite");
  g.lat_deg = 91;
  EXPECT_EQ(message([&] { encode(g); }), "encode GGA: lat_deg = 91 is outside [-90, 90]");
  EXPECT_THAT(message([] { encode(Gga{}, "gp"); }), HasSubstr("talker 'gp' is not two upper-case letters"));
  EXPECT_THAT(message([] { encode(Gga{}, "GPS"); }), HasSubstr("talker 'GPS'"));
  EXPECT_THAT(message([] { encode(Gga{}, "PX"); }), HasSubstr("P is proprietary"));
  Gsa a;
  a.satellite_ids.assign(13, 1);
  EXPECT_EQ(message([&] { encode(a); }), "encode GSA: satellite_ids has 13 ids, a GSA holds at most 12");
  Rmc r;
  r.date = Date{2080, 1, 1};
  EXPECT_THAT(message([&] { encode(r); }), HasSubstr("encode RMC: date = 2080-1-1 is not a date in 1980–2079"));
  r.date = Date{2023, 2, 29};
  EXPECT_THAT(message([&] { encode(r); }), HasSubstr("2023-2-29 is not a date"));
  Plvh v;
  v.vn_mps = std::numeric_limits<double>::infinity();
  EXPECT_EQ(message([&] { encode(v); }), "encode PLVH: vn_mps is not finite");
  Rmc m;
  m.mode = 'X';
  EXPECT_THAT(message([&] { encode(m); }), HasSubstr("mode = 'X' is not one of"));
  Zda z;
  z.time_of_day_s = -1;
  EXPECT_THAT(message([&] { encode(z); }), HasSubstr("time_of_day_s = -1 is outside [0, 86401]"));
}

TEST(Encode, RandomRoundTripsGiveTheValuesBackWithinTheResolution) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  const auto in = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
  for (int i = 0; i < 2000; ++i) {
    Gga g;
    g.time_of_day_s = in(0, 86399.99);
    g.lat_deg = in(-90, 90);
    g.lon_deg = in(-180, 180);
    g.fix_quality = static_cast<int>(in(0, 8.99));
    g.satellites = static_cast<int>(in(0, 40));
    g.hdop = in(0, 50);
    g.alt_msl_m = in(-500, 9000);
    g.geoid_sep_m = in(-110, 90);
    g.dgps_age_s = in(0, 100);
    g.dgps_station = static_cast<int>(in(0, 1023.99));
    const auto b = reparse<Gga>(encode(g, "GN"));
    near(b.time_of_day_s, g.time_of_day_s, 0.01, "time");
    near(b.lat_deg, g.lat_deg, 1e-5 / 60, "lat");
    near(b.lon_deg, g.lon_deg, 1e-5 / 60, "lon");
    EXPECT_EQ(b.fix_quality, g.fix_quality);
    EXPECT_EQ(b.satellites, g.satellites);
    near(b.hdop, g.hdop, 0.01, "hdop");
    near(b.alt_msl_m, g.alt_msl_m, 0.01, "alt");
    near(b.geoid_sep_m, g.geoid_sep_m, 0.01, "sep");
    near(b.dgps_age_s, g.dgps_age_s, 0.1, "age");
    EXPECT_EQ(b.dgps_station, g.dgps_station);

    Rmc r;
    r.time_of_day_s = in(0, 86399.99);
    r.valid = u(rng) < 0.5;
    r.lat_deg = in(-90, 90);
    r.lon_deg = in(-180, 180);
    r.speed_mps = in(0, 300);
    r.track_deg = in(0, 359.99);
    r.date = date_of_days(static_cast<int>(in(3653, 40000)));
    r.magvar_deg = in(-180, 180);
    r.mode = "ADEN"[i % 4];
    if (i % 3 == 0) r.nav_status = 'S';
    const auto rb = reparse<Rmc>(encode(r));
    near(rb.time_of_day_s, r.time_of_day_s, 0.01, "time");
    EXPECT_EQ(rb.valid, r.valid);
    near(rb.lat_deg, r.lat_deg, 1e-5 / 60, "lat");
    near(rb.lon_deg, r.lon_deg, 1e-5 / 60, "lon");
    near(rb.speed_mps, r.speed_mps, 0.001 * kKnot, "speed");
    near(rb.track_deg, r.track_deg, 0.01, "track");
    EXPECT_EQ(rb.date, r.date);
    near(rb.magvar_deg, r.magvar_deg, 0.1, "magvar");
    EXPECT_EQ(rb.mode, r.mode);
    EXPECT_EQ(rb.nav_status, r.nav_status);

    Vtg v;
    v.track_deg = in(0, 359.99);
    v.track_mag_deg = in(0, 359.99);
    v.speed_mps = in(0, 300);
    const auto vb = reparse<Vtg>(encode(v));
    near(vb.track_deg, v.track_deg, 0.01, "track");
    near(vb.track_mag_deg, v.track_mag_deg, 0.01, "track mag");
    near(vb.speed_mps, v.speed_mps, 0.001 * kKnot, "speed");

    Gst s;
    s.time_of_day_s = in(0, 86399.99);
    s.rms_m = in(0, 100);
    s.sigma_major_m = in(0, 100);
    s.sigma_minor_m = in(0, 100);
    s.orientation_deg = in(0, 359.9);
    s.sigma_lat_m = in(0, 100);
    s.sigma_lon_m = in(0, 100);
    s.sigma_alt_m = in(0, 100);
    const auto sb = reparse<Gst>(encode(s));
    near(sb.rms_m, s.rms_m, 0.001, "rms");
    near(sb.sigma_major_m, s.sigma_major_m, 0.001, "major");
    near(sb.sigma_minor_m, s.sigma_minor_m, 0.001, "minor");
    near(sb.orientation_deg, s.orientation_deg, 0.1, "orientation");
    near(sb.sigma_lat_m, s.sigma_lat_m, 0.001, "sigma lat");
    near(sb.sigma_lon_m, s.sigma_lon_m, 0.001, "sigma lon");
    near(sb.sigma_alt_m, s.sigma_alt_m, 0.001, "sigma alt");

    Gsa a;
    a.selection = 'A';
    a.fix_type = 1 + i % 3;
    for (int k = 0; k < i % 13; ++k) a.satellite_ids.push_back(1 + (k * 7 + i) % 200);
    a.pdop = in(0, 30);
    a.hdop = in(0, 30);
    a.vdop = in(0, 30);
    if (i % 2) a.system_id = 1 + i % 6;
    const auto ab = reparse<Gsa>(encode(a, "GN"));
    EXPECT_EQ(ab.satellite_ids, a.satellite_ids);
    EXPECT_EQ(ab.fix_type, a.fix_type);
    EXPECT_EQ(ab.system_id, a.system_id);
    near(ab.pdop, a.pdop, 0.01, "pdop");
    near(ab.hdop, a.hdop, 0.01, "hdop");
    near(ab.vdop, a.vdop, 0.01, "vdop");

    Zda z;
    z.time_of_day_s = in(0, 86399.99);
    z.date = date_of_days(static_cast<int>(in(-20000, 100000)));
    z.zone_hours = static_cast<int>(in(-13, 13));
    z.zone_minutes = static_cast<int>(in(0, 59));
    const auto zb = reparse<Zda>(encode(z));
    near(zb.time_of_day_s, z.time_of_day_s, 0.01, "time");
    EXPECT_EQ(zb.date, z.date);
    EXPECT_EQ(zb.zone_hours, z.zone_hours);
    EXPECT_EQ(zb.zone_minutes, z.zone_minutes);

    Pltf f;
    f.time_of_day_s = in(0, 86399.99);
    f.lat_deg = in(-90, 90);
    f.lon_deg = in(-180, 180);
    f.max_elevation_deg = in(0, 90);
    f.direction = i % 2 ? PassDirection::northbound : PassDirection::southbound;
    f.side = i % 3 ? SubpointSide::east : SubpointSide::west;
    if (i % 4) f.sigma_m = in(0, 2000);
    const auto fb = reparse<Pltf>(encode(f));
    near(fb.time_of_day_s, f.time_of_day_s, 0.01, "time");
    near(fb.lat_deg, f.lat_deg, 1e-4 / 60, "lat");
    near(fb.lon_deg, f.lon_deg, 1e-4 / 60, "lon");
    near(fb.max_elevation_deg, f.max_elevation_deg, 0.1, "max elevation");
    EXPECT_EQ(fb.direction, f.direction);
    EXPECT_EQ(fb.side, f.side);
    near(fb.sigma_m, f.sigma_m, 0.1, "sigma");

    Plvh h;
    h.time_of_day_s = in(0, 86399.99);
    h.vn_mps = in(-40, 40);
    h.ve_mps = in(-40, 40);
    h.alt_msl_m = in(-400, 6000);
    const auto hb = reparse<Plvh>(encode(h));
    near(hb.time_of_day_s, h.time_of_day_s, 0.01, "time");
    near(hb.vn_mps, h.vn_mps, 0.001, "vn");
    near(hb.ve_mps, h.ve_mps, 0.001, "ve");
    near(hb.alt_msl_m, h.alt_msl_m, 0.01, "h");
    if (::testing::Test::HasFailure()) break;  // one bad draw is enough to read
  }
}

TEST(Encode, EveryCorpusSentenceReencodesStably) {
  // encode(parse(line)) is a fixed point after one round: the printed value parses to the double
  // nearest it, which prints the same digits again.
  const auto dir = std::filesystem::path(PLANS_TEST_DATA_DIR) / "nmea" / "gpsd-3.22";
  int reencoded = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".log") continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    Framer framer;
    auto lines = framer.feed(ss.str());
    for (auto& l : framer.finish()) lines.push_back(std::move(l));
    for (const auto& l : lines) {
      if (!l.result.ok()) continue;
      const std::string once = encode(*l.result.sentence);
      const auto r = parse(once);
      ASSERT_TRUE(r.ok()) << l.text << " → " << once << ": " << r.message;
      EXPECT_EQ(r.sentence->talker, l.result.sentence->talker);
      EXPECT_EQ(type_name(*r.sentence), type_name(*l.result.sentence));
      EXPECT_EQ(encode(*r.sentence), once) << l.text;
      ++reencoded;
    }
  }
  EXPECT_EQ(reencoded, 4614);  // as many as test_golden_logs decodes
}

}  // namespace
}  // namespace plans::nmea
