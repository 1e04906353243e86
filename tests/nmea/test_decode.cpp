// The fields of each supported sentence type, decoded through parse(). Sentences are real ones
// from gpsd's logs where possible.
#include "bridges/nmea/decode.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "bridges/nmea/checksum.hpp"
#include "bridges/nmea/parser.hpp"

namespace plans::nmea {
namespace {

using ::testing::HasSubstr;

constexpr double kKnot = 1852.0 / 3600.0;

template <class T>
T decoded(const std::string& line) {
  const auto r = parse(line);
  EXPECT_TRUE(r.ok()) << line << ": " << r.message;
  if (!r.ok()) return T{};
  const T* p = std::get_if<T>(&r.sentence->payload);
  EXPECT_TRUE(p) << line;
  return p ? *p : T{};
}

// parse() of the body with a correct checksum: the message, or "" if it decodes.
std::string error(const std::string& body) {
  const auto r = parse(with_checksum(body));
  return r.ok() ? "" : r.message;
}

TEST(DecodeGga, AllFields) {
  const auto g = decoded<Gga>(
      "$GPGGA,212614.879,4839.9488,N,00214.8863,E,1,04,2.2,133.1,M,47.3,M,,0000*55");
  EXPECT_DOUBLE_EQ(*g.time_of_day_s, 21 * 3600 + 26 * 60 + 14.879);
  EXPECT_NEAR(*g.lat_deg, 48.665813333, 5e-10);  // gpsd's value for this sentence
  EXPECT_NEAR(*g.lon_deg, 2.248105000, 5e-10);
  EXPECT_EQ(g.fix_quality, 1);
  EXPECT_EQ(g.satellites, 4);
  EXPECT_EQ(g.hdop, 2.2);
  EXPECT_EQ(g.alt_msl_m, 133.1);
  EXPECT_EQ(g.geoid_sep_m, 47.3);
  EXPECT_FALSE(g.dgps_age_s);
  EXPECT_EQ(g.dgps_station, 0);
}

TEST(DecodeGga, DifferentialAndSouthWest) {
  const auto g = decoded<Gga>(with_checksum(
      "GNGGA,000001.5,3345.1234,S,15112.5,W,2,12,0.9,-12.5,M,-1.0,M,3.5,0123"));
  EXPECT_NEAR(*g.lat_deg, -(33 + 45.1234 / 60), 1e-12);
  EXPECT_NEAR(*g.lon_deg, -(151 + 12.5 / 60), 1e-12);
  EXPECT_EQ(g.fix_quality, 2);
  EXPECT_EQ(g.alt_msl_m, -12.5);
  EXPECT_EQ(g.dgps_age_s, 3.5);
  EXPECT_EQ(g.dgps_station, 123);
}

TEST(DecodeGga, NoFixLeavesFieldsEmpty) {
  const auto g = decoded<Gga>("$GPGGA,030851.00,,,,,0,03,9.93,,,,,,*59");
  EXPECT_TRUE(g.time_of_day_s);
  EXPECT_FALSE(g.lat_deg);
  EXPECT_FALSE(g.lon_deg);
  EXPECT_EQ(g.fix_quality, 0);
  EXPECT_EQ(g.satellites, 3);
  EXPECT_FALSE(g.alt_msl_m);
  EXPECT_FALSE(g.geoid_sep_m);
  const auto empty = decoded<Gga>(with_checksum("GPGGA,,,,,,,,,,,,,,"));
  EXPECT_EQ(empty, Gga{});
}

TEST(DecodeGga, Errors) {
  EXPECT_EQ(error("GPGGA,1,2"), "GGA: 2 fields after the address, expected 14");
  EXPECT_EQ(error("GPGGA,,,,,,9,,,,,,,,"), "GGA field 6 (fix quality): '9' is outside [0, 8]");
  EXPECT_EQ(error("GPGGA,,,,,,,,,100,F,,,,"), "GGA field 10 (altitude unit): 'F' is not the unit M");
  EXPECT_EQ(error("GPGGA,,,,,,,,,,,,,,2000"),
            "GGA field 14 (differential station id): '2000' is outside [0, 1023]");
  EXPECT_EQ(error("GPGGA,,4807.0,N,,,,,-1,,,,,,"), "GGA field 8 (HDOP): '-1' is outside [0, 1000]");
}

TEST(DecodeRmc, Nmea23WithMode) {
  const auto r = decoded<Rmc>("$GPRMC,193221.00,A,2037.7279,N,08704.0848,W,00.1,201.8,231207,01,W,A*2D");
  EXPECT_DOUBLE_EQ(*r.time_of_day_s, 19 * 3600 + 32 * 60 + 21);
  EXPECT_EQ(r.valid, true);
  EXPECT_NEAR(*r.lat_deg, 20.628798333, 5e-10);
  EXPECT_NEAR(*r.lon_deg, -87.068080000, 5e-10);
  EXPECT_NEAR(*r.speed_mps, 0.1 * kKnot, 1e-12);
  EXPECT_EQ(r.track_deg, 201.8);
  EXPECT_EQ(r.date, (Date{2007, 12, 23}));
  EXPECT_EQ(r.magvar_deg, -1.0);  // west
  EXPECT_EQ(r.mode, 'A');
  EXPECT_FALSE(r.nav_status);
}

TEST(DecodeRmc, Nmea20And41) {
  const auto old = decoded<Rmc>(with_checksum("GPRMC,225446,A,4916.45,N,12311.12,W,000.5,054.7,191194,020.3,E"));
  EXPECT_EQ(old.magvar_deg, 20.3);
  EXPECT_FALSE(old.mode);
  EXPECT_EQ(old.date, (Date{1994, 11, 19}));
  const auto v41 = decoded<Rmc>(with_checksum("GNRMC,001031.00,A,4404.13993,N,12118.86023,W,0.146,,100117,,,A,V"));
  EXPECT_EQ(v41.mode, 'A');
  EXPECT_EQ(v41.nav_status, 'V');
  EXPECT_FALSE(v41.track_deg);
  EXPECT_FALSE(v41.magvar_deg);
}

TEST(DecodeRmc, VoidStatus) {
  const auto r = decoded<Rmc>("$GPRMC,030851.00,V,,,,,,,100806,,,N*7D");
  EXPECT_EQ(r.valid, false);
  EXPECT_EQ(r.mode, 'N');
  EXPECT_EQ(r.date, (Date{2006, 8, 10}));
  EXPECT_FALSE(r.lat_deg);
}

TEST(DecodeRmc, SirfElevenFieldsWithTheModeLast) {
  // Motorola T805 (SiRF III): magnetic variation "0" and the mode, no variation direction.
  const auto r = decoded<Rmc>("$GPRMC,212614.879,A,4839.9488,N,00214.8863,E,0.56,344.41,181207,0,A*77");
  EXPECT_EQ(r.mode, 'A');
  EXPECT_EQ(r.magvar_deg, 0.0);
  const auto n = decoded<Rmc>("$GPRMC,212607.891,V,,,,,,,181207,0,N*5C");
  EXPECT_EQ(n.mode, 'N');
  // A non-zero variation without its direction has no sign: dropped.
  const auto s = decoded<Rmc>(with_checksum("GPRMC,212614.879,A,4839.9488,N,00214.8863,E,0.56,344.41,181207,2.5,D"));
  EXPECT_FALSE(s.magvar_deg);
  EXPECT_EQ(s.mode, 'D');
}

TEST(DecodeRmc, Errors) {
  EXPECT_EQ(error("GPRMC,,X,,,,,,,,,"), "RMC field 2 (status): 'X' is not one of A, V");
  EXPECT_EQ(error("GPRMC,,A,,,,,,,321207,,"), "RMC field 9 (date): '321207' is not a calendar date");
  EXPECT_EQ(error("GPRMC,,A,,,,,,,,1.0,"),
            "RMC field 11 (magnetic variation direction): empty, expected E or W");
  EXPECT_EQ(error("GPRMC,,A,,,,,,400,,,"),
            "RMC field 8 (course over ground): '400' is outside [0, 360]");
  EXPECT_EQ(error("GPRMC,,A,,,,,-1,,,,"),
            "RMC field 7 (speed over ground, knots): '-1' is outside [0, 100000]");
  EXPECT_EQ(error("GPRMC,,A,,,,,,,,,,Z"), "RMC field 12 (mode indicator): 'Z' is not one of A, D, E, F, M, N, P, R, S");
  EXPECT_EQ(error("GPRMC,,A,,,,,,,,"), "RMC: 10 fields after the address, expected 11, 12 or 13");
}

TEST(DecodeVtg, ModernAndNmea1Forms) {
  const auto v = decoded<Vtg>("$GPVTG,230.5,T,229.1,M,5.6,N,10.4,K,A*19");
  EXPECT_EQ(v.track_deg, 230.5);
  EXPECT_EQ(v.track_mag_deg, 229.1);
  EXPECT_NEAR(*v.speed_mps, 5.6 * kKnot, 1e-12);  // from knots, not the rounded km/h
  EXPECT_EQ(v.mode, 'A');
  const auto old = decoded<Vtg>(with_checksum("GPVTG,054.7,034.4,005.5,010.2"));
  EXPECT_EQ(old.track_deg, 54.7);
  EXPECT_EQ(old.track_mag_deg, 34.4);
  EXPECT_NEAR(*old.speed_mps, 5.5 * kKnot, 1e-12);
  const auto kmh = decoded<Vtg>(with_checksum("GPVTG,,T,,M,,N,36.0,K"));
  EXPECT_NEAR(*kmh.speed_mps, 10.0, 1e-12);
  EXPECT_FALSE(kmh.track_deg);
  EXPECT_FALSE(kmh.mode);
  const auto none = decoded<Vtg>("$GPVTG,,,,,,,,,N*30");  // u-blox without a fix: no unit letters either
  EXPECT_FALSE(none.speed_mps);
  EXPECT_EQ(none.mode, 'N');
}

TEST(DecodeVtg, Errors) {
  EXPECT_EQ(error("GPVTG,,T,,M,2C"), "VTG: 5 fields after the address, expected 4, 8 or 9");
  EXPECT_EQ(error("GPVTG,10,M,,M,,N,,K"), "VTG field 2 (true course unit): 'M' is not the unit T");
}

TEST(DecodeGst, AllFields) {
  const auto g = decoded<Gst>(with_checksum("GPGST,182141.000,15.5,15.3,7.2,21.8,0.9,0.5,0.8"));
  EXPECT_DOUBLE_EQ(*g.time_of_day_s, 18 * 3600 + 21 * 60 + 41);
  EXPECT_EQ(g.rms_m, 15.5);
  EXPECT_EQ(g.sigma_major_m, 15.3);
  EXPECT_EQ(g.sigma_minor_m, 7.2);
  EXPECT_EQ(g.orientation_deg, 21.8);
  EXPECT_EQ(g.sigma_lat_m, 0.9);
  EXPECT_EQ(g.sigma_lon_m, 0.5);
  EXPECT_EQ(g.sigma_alt_m, 0.8);
}

TEST(DecodeGst, NegativeOrientationIsTheSameAxisIn0To360) {
  const auto g = decoded<Gst>("$GPGST,232713.000,1.3,105.1,9.1,-40.9,0.3,0.3,0.6*78");  // SkyTraq
  EXPECT_NEAR(*g.orientation_deg, 319.1, 1e-12);
  EXPECT_THAT(error("GPGST,,,,,-181,,,"), HasSubstr("'-181' is outside [-180, 360]"));
}

TEST(DecodeGsa, SatellitesAndDops) {
  const auto g = decoded<Gsa>("$GPGSA,A,3,10,28,09,13,,,,,,,,,03.4,01.7,03.0*00");
  EXPECT_EQ(g.selection, 'A');
  EXPECT_EQ(g.fix_type, 3);
  EXPECT_EQ(g.satellite_ids, (std::vector<int>{10, 28, 9, 13}));
  EXPECT_EQ(g.pdop, 3.4);
  EXPECT_EQ(g.hdop, 1.7);
  EXPECT_EQ(g.vdop, 3.0);
  EXPECT_FALSE(g.system_id);
  const auto v411 = decoded<Gsa>(with_checksum("GNGSA,A,3,65,67,80,81,82,88,66,,,,,,1.2,0.7,1.0,2"));
  EXPECT_EQ(v411.system_id, 2);
  EXPECT_EQ(v411.satellite_ids.size(), 7u);
  EXPECT_EQ(error("GPGSA,A,1,,,,"), "GSA: 6 fields after the address, expected 17 or 18");
  EXPECT_EQ(error("GPGSA,A,4,,,,,,,,,,,,,,,"), "GSA field 2 (fix type): '4' is outside [1, 3]");
}

TEST(DecodeZda, DateAndZone) {
  const auto z = decoded<Zda>("$GPZDA,094737,20,08,2018,-01,00*6B");
  EXPECT_DOUBLE_EQ(*z.time_of_day_s, 9 * 3600 + 47 * 60 + 37);
  EXPECT_EQ(z.date, (Date{2018, 8, 20}));
  EXPECT_EQ(z.zone_hours, -1);
  EXPECT_EQ(z.zone_minutes, 0);
  const auto nozone = decoded<Zda>("$GPZDA,143054.000,18,07,2008,,*55");
  EXPECT_FALSE(nozone.zone_hours);
  const auto nodate = decoded<Zda>(with_checksum("GPZDA,143054.000,,,,,"));
  EXPECT_FALSE(nodate.date);
}

TEST(DecodeZda, Errors) {
  EXPECT_EQ(error("GPZDA,143054,30,02,2008,,"), "ZDA field 2 (day): '30' is not a day of 2008-02");
  EXPECT_EQ(error("GPZDA,143054,18,,2008,,"),
            "ZDA field 3 (date): empty, expected day, month and year all present or all empty");
  EXPECT_EQ(error("GPZDA,143054,18,07,08,,"), "ZDA field 4 (year): '08' is outside [1900, 9999]");
}

TEST(DecodePltf, TheContractSentence) {
  const auto p = decoded<Pltf>(with_checksum("PPLTF,123456.50,7500.1234,N,09500.5678,W,42.5,S,E,150"));
  EXPECT_DOUBLE_EQ(p.time_of_day_s, 12 * 3600 + 34 * 60 + 56.5);
  EXPECT_NEAR(p.lat_deg, 75 + 0.1234 / 60, 1e-12);
  EXPECT_NEAR(p.lon_deg, -(95 + 0.5678 / 60), 1e-12);
  EXPECT_EQ(p.max_elevation_deg, 42.5);
  EXPECT_EQ(p.direction, PassDirection::southbound);
  EXPECT_EQ(p.side, SubpointSide::east);
  EXPECT_EQ(p.sigma_m, 150.0);
  const auto d = decoded<Pltf>(with_checksum("PPLTF,000000,0000.0000,S,00000.0000,E,10,N,W,"));
  EXPECT_FALSE(d.sigma_m);  // the receiver's default
  EXPECT_EQ(d.direction, PassDirection::northbound);
  EXPECT_EQ(d.side, SubpointSide::west);
}

TEST(DecodePltf, EveryFieldButSigmaIsRequired) {
  EXPECT_EQ(error("PPLTF,,7500.1234,N,09500.5678,W,42.5,S,E,"),
            "PLTF field 1 (time of closest approach): empty, expected hhmmss.ss");
  EXPECT_EQ(error("PPLTF,123456,,,09500.5678,W,42.5,S,E,"), "PLTF field 2 (latitude): empty, expected ddmm.mmmm");
  EXPECT_EQ(error("PPLTF,123456,7500.1,N,,,42.5,S,E,"), "PLTF field 4 (longitude): empty, expected dddmm.mmmm");
  EXPECT_EQ(error("PPLTF,123456,7500.1,N,09500.5,W,,S,E,"),
            "PLTF field 6 (maximum elevation): empty, expected degrees");
  EXPECT_EQ(error("PPLTF,123456,7500.1,N,09500.5,W,95,S,E,"),
            "PLTF field 6 (maximum elevation): '95' is outside [0, 90]");
  EXPECT_EQ(error("PPLTF,123456,7500.1,N,09500.5,W,42,,E,"),
            "PLTF field 7 (direction of travel): empty, expected N or S");
  EXPECT_EQ(error("PPLTF,123456,7500.1,N,09500.5,W,42,N,X,"),
            "PLTF field 8 (subpoint side): 'X' is not one of E, W");
  EXPECT_EQ(error("PPLTF,123456,7500.1,N,09500.5,W,42,N,E"), "PLTF: 8 fields after the address, expected 9");
}

TEST(DecodePlvh, TheContractSentence) {
  const auto p = decoded<Plvh>(with_checksum("PPLVH,235959.99,-1.250,3.500,-12.75"));
  EXPECT_DOUBLE_EQ(p.time_of_day_s, 86399.99);
  EXPECT_EQ(p.vn_mps, -1.25);
  EXPECT_EQ(p.ve_mps, 3.5);
  EXPECT_EQ(p.alt_msl_m, -12.75);
  EXPECT_EQ(error("PPLVH,235959.99,,3.5,1"), "PLVH field 2 (velocity north): empty, expected m/s");
  EXPECT_EQ(error("PPLVH,235959.99,1,3.5"), "PLVH: 3 fields after the address, expected 4");
  EXPECT_EQ(error("PPLVH,235959.99,1,3.5,x"), "PLVH field 4 (height above geoid): 'x' is not a number");
}

TEST(SupportedType, Addresses) {
  EXPECT_EQ(detail::supported_type("GPGGA"), "GGA");
  EXPECT_EQ(detail::supported_type("BDGSA"), "GSA");
  EXPECT_EQ(detail::supported_type("PPLTF"), "PLTF");
  EXPECT_EQ(detail::supported_type("PPLVH"), "PLVH");
  EXPECT_FALSE(detail::supported_type("GPGSV"));
  EXPECT_FALSE(detail::supported_type("PGGGA"));   // proprietary, not talker "PG"
  EXPECT_FALSE(detail::supported_type("G1GGA"));
  EXPECT_FALSE(detail::supported_type("GPGGAX"));
  EXPECT_FALSE(detail::supported_type("PPLXX"));
  EXPECT_FALSE(detail::supported_type(""));
}

}  // namespace
}  // namespace plans::nmea
