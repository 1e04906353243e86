// NMEA 0183 sentences the receiver bridge understands, as plain values.
//
// Units and conventions for every struct below:
//  - time_of_day_s: UTC seconds since midnight, [0, 86401) (a leap second 23:59:60.x reads as
//    86400.x). The date, where a sentence carries one, is a separate Date.
//  - lat_deg / lon_deg: geodetic, in the receiver's datum (WGS84 for GNSS receivers), +north /
//    +east, [-90, 90] / [-180, 180].
//  - Angles of direction (track, orientation) are degrees clockwise from true north, [0, 360),
//    unless the name says magnetic ("_mag_").
//  - Speeds are m/s over ground; knots and km/h on the wire are converted (1 kn = 1852/3600 m/s).
//  - Lengths are metres.
// A std::optional is empty when the sentence left that field empty (receivers leave most fields
// empty before they have a fix); the parser never invents a value.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace plans::nmea {

// A UTC calendar date (Gregorian). RMC carries a two-digit year, read as 1980–2079 (GPS did not
// exist before 1980); ZDA carries all four digits.
struct Date {
  int year = 1970;
  int month = 1;  // 1–12
  int day = 1;    // 1–31, valid for the month
  bool operator==(const Date&) const = default;
};

// GGA: fix data.
struct Gga {
  std::optional<double> time_of_day_s;
  std::optional<double> lat_deg;
  std::optional<double> lon_deg;
  // 0 invalid, 1 GNSS, 2 differential, 3 PPS, 4 RTK fixed, 5 RTK float, 6 estimated (dead
  // reckoning), 7 manual input, 8 simulator.
  std::optional<int> fix_quality;
  std::optional<int> satellites;        // satellites used in the fix
  std::optional<double> hdop;           // horizontal dilution of precision, dimensionless
  std::optional<double> alt_msl_m;      // antenna altitude above mean sea level (the geoid), +up
  std::optional<double> geoid_sep_m;    // geoid above the WGS84 ellipsoid (height = alt + sep)
  std::optional<double> dgps_age_s;     // age of the differential corrections
  std::optional<int> dgps_station;      // differential reference station id, 0–1023
  bool operator==(const Gga&) const = default;
};

// RMC: recommended minimum navigation data.
struct Rmc {
  std::optional<double> time_of_day_s;
  std::optional<bool> valid;            // status field: true 'A' (valid), false 'V' (warning)
  std::optional<double> lat_deg;
  std::optional<double> lon_deg;
  std::optional<double> speed_mps;      // from the knots field
  std::optional<double> track_deg;      // course over ground, true
  std::optional<Date> date;
  // Magnetic variation, +east (true = magnetic + magvar). SiRF receivers send 11 fields with the
  // mode indicator where the variation's E/W belongs: then only a zero variation is kept (the
  // sign of any other is unknown) and the mode is read from field 11.
  std::optional<double> magvar_deg;
  // NMEA 2.3 mode: 'A' autonomous, 'D' differential, 'E' estimated, 'F' RTK float, 'M' manual,
  // 'N' not valid, 'P' precise, 'R' RTK fixed, 'S' simulator.
  std::optional<char> mode;
  // NMEA 4.1 navigational status: 'S' safe, 'C' caution, 'U' unsafe, 'V' not valid.
  std::optional<char> nav_status;
  bool operator==(const Rmc&) const = default;
};

// VTG: course and speed over ground. NMEA 1.x receivers send the four values without the unit
// letters ("VTG,054.7,034.4,005.5,010.2"); both forms give the same struct.
struct Vtg {
  std::optional<double> track_deg;      // course over ground, true
  std::optional<double> track_mag_deg;  // course over ground, magnetic
  std::optional<double> speed_mps;      // from the knots field, else from the km/h field
  std::optional<char> mode;             // as Rmc::mode (NMEA 2.3)
  bool operator==(const Vtg&) const = default;
};

// GST: pseudorange error statistics (1σ).
struct Gst {
  std::optional<double> time_of_day_s;
  std::optional<double> rms_m;              // RMS of the pseudorange residuals
  std::optional<double> sigma_major_m;      // semi-major axis of the error ellipse
  std::optional<double> sigma_minor_m;      // semi-minor axis
  std::optional<double> orientation_deg;    // of the semi-major axis, clockwise from true north,
                                            // [0, 360) (SkyTraq's negative angles are brought in)
  std::optional<double> sigma_lat_m;
  std::optional<double> sigma_lon_m;
  std::optional<double> sigma_alt_m;
  bool operator==(const Gst&) const = default;
};

// GSA: DOP and active satellites.
struct Gsa {
  std::optional<char> selection;        // 'M' manual, 'A' automatic 2D/3D
  std::optional<int> fix_type;          // 1 no fix, 2 2D, 3 3D
  std::vector<int> satellite_ids;       // ids used in the fix, in the order sent (empty slots left out)
  std::optional<double> pdop;
  std::optional<double> hdop;
  std::optional<double> vdop;
  // NMEA 4.11 system id: 1 GPS, 2 GLONASS, 3 Galileo, 4 BeiDou, 5 QZSS, 6 NavIC.
  std::optional<int> system_id;
  bool operator==(const Gsa&) const = default;
};

// ZDA: time and date.
struct Zda {
  std::optional<double> time_of_day_s;
  std::optional<Date> date;             // only when day, month and year are all present
  std::optional<int> zone_hours;        // local zone = UTC + zone_hours:zone_minutes, −13..13
  std::optional<int> zone_minutes;      // 0–59, same sign as the hours on the wire
  bool operator==(const Zda&) const = default;
};

// $PPLTF: a Transit-type (Doppler) fix, sent by the Doppler receiver after a satellite pass.
//   $PPLTF,hhmmss.ss,ddmm.mmmm,N|S,dddmm.mmmm,E|W,maxelev_deg,N|S,E|W,sigma_m*hh
// Every field but sigma is required: a fix without its pass geometry cannot be used.
enum class PassDirection { northbound, southbound };  // satellite's latitude rising / falling
enum class SubpointSide { east, west };  // satellite subpoint at closest approach east/west of the fix
struct Pltf {
  double time_of_day_s = 0;        // time of closest approach
  double lat_deg = 0;              // fix position at closest approach
  double lon_deg = 0;
  double max_elevation_deg = 0;    // the pass's maximum elevation angle, (0, 90)
  PassDirection direction = PassDirection::northbound;
  SubpointSide side = SubpointSide::east;
  std::optional<double> sigma_m;   // static 1σ horizontal error; empty = the receiver default
  bool operator==(const Pltf&) const = default;
};

// $PPLVH: velocity/height aiding, written by PLANS once a second for a receiver that takes it.
//   $PPLVH,hhmmss.ss,vn_mps,ve_mps,h_m*hh
struct Plvh {
  double time_of_day_s = 0;
  double vn_mps = 0;               // velocity north, +north
  double ve_mps = 0;               // velocity east, +east
  double alt_msl_m = 0;            // height above the geoid (h_m on the wire), +up
  bool operator==(const Plvh&) const = default;
};

using Payload = std::variant<Gga, Rmc, Vtg, Gst, Gsa, Zda, Pltf, Plvh>;

// One decoded sentence. `talker` is the two-character talker id of a standard sentence ("GP",
// "GN", "GL", "GA", "GB", "BD", "QZ", ...) and "P" for a proprietary one ($PPLTF, $PPLVH), whose
// type is then "PLTF" / "PLVH" (manufacturer mnemonic "PL" + the sentence).
struct Sentence {
  std::string talker;
  Payload payload;
  bool operator==(const Sentence&) const = default;
};

// "GGA", "RMC", "VTG", "GST", "GSA", "ZDA", "PLTF" or "PLVH".
std::string_view type_name(const Payload& payload);
inline std::string_view type_name(const Sentence& s) { return type_name(s.payload); }

// The UTC time of day the sentence carries, if any (VTG and GSA carry none).
std::optional<double> time_of_day_s(const Payload& payload);

}  // namespace plans::nmea
