// plansctl nmea: decode a file of NMEA sentences (a receiver capture or a recorded session's
// nmea.log) the way the daemon's receiver bridge does.
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <istream>
#include <ostream>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>

#include <nlohmann/json.hpp>

#include "bridges/nmea/clock.hpp"
#include "bridges/nmea/framer.hpp"
#include "bridges/nmea/parser.hpp"
#include "tools/cli/args.hpp"
#include "tools/plansctl/commands.hpp"

namespace plans::plansctl {

using cli::Options;
using cli::UsageError;

const char* const nmea_help = R"(usage: plansctl nmea FILE [--json]

Decodes the NMEA 0183 sentences in FILE ('-' for standard input), one sentence a line, as the
receiver bridge does: GGA, RMC, VTG, GST, GSA, ZDA from any talker, and the PLANS sentences
$PPLTF (Transit-type fix) and $PPLVH (velocity/height aiding). Checksums are verified when
present. A line may start with the timestamp of a recorded session, "(1733000000.250000) $GPGGA,...",
which is skipped. Blank lines and lines starting with '#' are skipped too.
  --json   print one JSON object per decoded sentence (JSON Lines) with the fields it carried:
           "talker", "sentence" (GGA, RMC, ...), "time" (ISO 8601 UTC), "lat_deg", "lon_deg",
           "alt_msl_m", "geoid_sep_m", "speed_mps", "track_deg", "fix_quality", "hdop", "vdop",
           "pdop", "satellites", "sigma_lat_m", "sigma_lon_m", ... (see the list below)
Without --json, one line per decoded sentence in a table.

"time" is the sentence's UTC time of day on the date of the latest RMC or ZDA that had one (with
midnight rollover); a sentence before any such date has no "time" (nor has VTG or GSA).
Other keys: GGA "dgps_age_s", "dgps_station"; RMC "valid", "date", "magvar_deg" (+east), "mode",
"nav_status"; VTG "track_mag_deg", "mode"; GST "rms_m", "sigma_major_m", "sigma_minor_m",
"orientation_deg", "sigma_alt_m"; GSA "selection", "fix_type", "satellite_ids", "system_id"
("satellites" is their count); ZDA "date", "zone_hours", "zone_minutes"; PLTF
"max_elevation_deg", "direction" (northbound/southbound), "side" (east/west), "sigma_m";
PLVH "vn_mps", "ve_mps", "alt_msl_m". Units: degrees, metres, m/s, seconds.

Invalid lines (bad checksum, malformed field, not a sentence, longer than 256 characters) go to
standard error with their line number and the reason; well-formed sentences of other types
(GSV, TXT, ...) are counted but not printed. A summary line on standard error ends the run.
Exit status: 0 every line valid, 1 invalid lines found (the output is still complete) or FILE
unreadable, 2 bad usage.
)";

namespace {

using nlohmann::ordered_json;

void put(ordered_json& j, const char* key, const std::optional<double>& v) {
  if (v) j[key] = *v;
}
void put(ordered_json& j, const char* key, const std::optional<int>& v) {
  if (v) j[key] = *v;
}
void put(ordered_json& j, const char* key, const std::optional<char>& v) {
  if (v) j[key] = std::string(1, *v);
}
std::string iso_date(const nmea::Date& d) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02d", d.year % 10000, d.month % 100, d.day % 100);
  return buf;
}
void put(ordered_json& j, const char* key, const std::optional<nmea::Date>& v) {
  if (v) j[key] = iso_date(*v);
}

ordered_json to_json(const nmea::Sentence& s, std::optional<double> utc) {
  ordered_json j;
  j["talker"] = s.talker;
  j["sentence"] = std::string(nmea::type_name(s));
  if (utc) j["time"] = nmea::iso8601(*utc);
  std::visit(
      [&j](const auto& p) {
        using T = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<T, nmea::Gga>) {
          put(j, "lat_deg", p.lat_deg);
          put(j, "lon_deg", p.lon_deg);
          put(j, "fix_quality", p.fix_quality);
          put(j, "satellites", p.satellites);
          put(j, "hdop", p.hdop);
          put(j, "alt_msl_m", p.alt_msl_m);
          put(j, "geoid_sep_m", p.geoid_sep_m);
          put(j, "dgps_age_s", p.dgps_age_s);
          put(j, "dgps_station", p.dgps_station);
        } else if constexpr (std::is_same_v<T, nmea::Rmc>) {
          if (p.valid) j["valid"] = *p.valid;
          put(j, "lat_deg", p.lat_deg);
          put(j, "lon_deg", p.lon_deg);
          put(j, "speed_mps", p.speed_mps);
          put(j, "track_deg", p.track_deg);
          put(j, "date", p.date);
          put(j, "magvar_deg", p.magvar_deg);
          put(j, "mode", p.mode);
          put(j, "nav_status", p.nav_status);
        } else if constexpr (std::is_same_v<T, nmea::Vtg>) {
          put(j, "track_deg", p.track_deg);
          put(j, "track_mag_deg", p.track_mag_deg);
          put(j, "speed_mps", p.speed_mps);
          put(j, "mode", p.mode);
        } else if constexpr (std::is_same_v<T, nmea::Gst>) {
          put(j, "rms_m", p.rms_m);
          put(j, "sigma_major_m", p.sigma_major_m);
          put(j, "sigma_minor_m", p.sigma_minor_m);
          put(j, "orientation_deg", p.orientation_deg);
          put(j, "sigma_lat_m", p.sigma_lat_m);
          put(j, "sigma_lon_m", p.sigma_lon_m);
          put(j, "sigma_alt_m", p.sigma_alt_m);
        } else if constexpr (std::is_same_v<T, nmea::Gsa>) {
          put(j, "selection", p.selection);
          put(j, "fix_type", p.fix_type);
          j["satellites"] = p.satellite_ids.size();
          j["satellite_ids"] = p.satellite_ids;
          put(j, "pdop", p.pdop);
          put(j, "hdop", p.hdop);
          put(j, "vdop", p.vdop);
          put(j, "system_id", p.system_id);
        } else if constexpr (std::is_same_v<T, nmea::Zda>) {
          put(j, "date", p.date);
          put(j, "zone_hours", p.zone_hours);
          put(j, "zone_minutes", p.zone_minutes);
        } else if constexpr (std::is_same_v<T, nmea::Pltf>) {
          j["lat_deg"] = p.lat_deg;
          j["lon_deg"] = p.lon_deg;
          j["max_elevation_deg"] = p.max_elevation_deg;
          j["direction"] = p.direction == nmea::PassDirection::northbound ? "northbound" : "southbound";
          j["side"] = p.side == nmea::SubpointSide::east ? "east" : "west";
          put(j, "sigma_m", p.sigma_m);
        } else {
          static_assert(std::is_same_v<T, nmea::Plvh>);
          j["vn_mps"] = p.vn_mps;
          j["ve_mps"] = p.ve_mps;
          j["alt_msl_m"] = p.alt_msl_m;
        }
      },
      s.payload);
  return j;
}

// The table's last column: "key value" pairs of everything but the talker, sentence and time,
// with the units the keys name.
std::string details(const ordered_json& j) {
  std::ostringstream out;
  out << std::fixed;
  for (const auto& [key, value] : j.items()) {
    if (key == "talker" || key == "sentence" || key == "time") continue;
    out << (out.tellp() > 0 ? "  " : "") << key << " ";
    if (value.is_number_float()) {
      const bool angle = key == "lat_deg" || key == "lon_deg";
      out << std::setprecision(angle ? 7 : 3) << value.get<double>();
    } else if (value.is_string()) {
      out << value.get<std::string>();
    } else {
      out << value.dump();
    }
  }
  return out.str();
}

// "(1733000000.250000) $GPGGA,..." → "$GPGGA,...". Returns false if the prefix is malformed.
bool strip_timestamp(std::string_view& line) {
  if (line.empty() || line[0] != '(') return true;
  const auto close = line.find(')');
  if (close == std::string_view::npos || close < 2 || !cli::parse_number(std::string(line.substr(1, close - 1)))) {
    return false;
  }
  line.remove_prefix(close + 1);
  while (!line.empty() && line[0] == ' ') line.remove_prefix(1);
  return true;
}

struct Counts {
  long lines = 0, decoded = 0, unsupported = 0, bad_checksum = 0, bad_syntax = 0;
  long invalid() const { return bad_checksum + bad_syntax; }
};

}  // namespace

int run_nmea(std::span<const std::string> args, std::istream& stdin_stream, std::ostream& out,
             std::ostream& err) {
  const Options opt(args, {}, {"json"});
  if (opt.positional().empty()) throw UsageError("FILE is required ('-' for standard input)");
  opt.max_positional(1);
  const std::string& file = opt.positional()[0];
  const bool json = opt.flag("json");

  std::ifstream file_stream;
  if (file != "-") {
    file_stream.open(file, std::ios::binary);
    if (!file_stream) throw std::runtime_error("cannot open '" + file + "': " + std::strerror(errno));
  }
  std::istream& in = file == "-" ? stdin_stream : file_stream;
  const std::string where = file == "-" ? "<stdin>" : file;

  nmea::DateTracker clock;
  Counts n;
  if (!json) out << "  line  sentence  time (UTC)                details\n";
  std::string raw;
  while (std::getline(in, raw)) {
    ++n.lines;
    std::string_view line = raw;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
    if (line.empty() || line[0] == '#') continue;
    const auto invalid = [&](nmea::Status status, const std::string& why) {
      ++(status == nmea::Status::bad_checksum ? n.bad_checksum : n.bad_syntax);
      err << where << ":" << n.lines << ": " << nmea::name(status) << ": " << why << "\n";
    };
    if (!strip_timestamp(line)) {
      const auto close = line.find(')');
      const auto prefix = line.substr(0, std::min<std::size_t>(close == line.npos ? line.size() : close + 1, 32));
      invalid(nmea::Status::bad_syntax, "timestamp prefix '" + std::string(prefix) +
                                            "' is not (seconds since 1970), expected e.g. (1733000000.250000)");
      continue;
    }
    if (line.size() > nmea::Framer::kDefaultMaxLineLength) {
      invalid(nmea::Status::bad_syntax, "longer than " + std::to_string(nmea::Framer::kDefaultMaxLineLength) +
                                            " characters (" + std::to_string(line.size()) + ")");
      continue;
    }
    const auto r = nmea::parse(line);
    if (r.status == nmea::Status::unsupported) {
      ++n.unsupported;
      continue;
    }
    if (!r.ok()) {
      invalid(r.status, r.message);
      continue;
    }
    ++n.decoded;
    const auto j = to_json(*r.sentence, clock.update(*r.sentence));
    if (json) {
      out << j.dump() << "\n";
    } else {
      const std::string sentence = r.sentence->talker + std::string(nmea::type_name(*r.sentence));
      out << std::setw(6) << n.lines << "  " << std::left << std::setw(8) << sentence << "  "
          << std::setw(24) << (j.contains("time") ? j["time"].get<std::string>() : "-") << std::right
          << "  " << details(j) << "\n";
    }
  }
  if (in.bad()) throw std::runtime_error("reading '" + where + "' failed");
  err << "plansctl nmea: " << where << ": " << n.lines << " lines, " << n.decoded << " decoded, "
      << n.unsupported << " unsupported, " << n.invalid() << " invalid (" << n.bad_checksum
      << " bad checksum, " << n.bad_syntax << " bad syntax)\n";
  return n.invalid() == 0 ? 0 : 1;
}

}  // namespace plans::plansctl
