// plansctl convert: latitude/longitude to UTM or UPS and MGRS.
#include <iomanip>
#include <ostream>

#include <nlohmann/json.hpp>

#include "filter/gridref.hpp"
#include "tools/cli/args.hpp"
#include "tools/plansctl/commands.hpp"

namespace plans::plansctl {

using cli::Options;
using cli::UsageError;

const char* const convert_help = R"(usage: plansctl convert --lat DEG --lon DEG [--json]

Grid references of a WGS84 position: UTM between 80°S and 84°N (with the Norway and Svalbard zone
exceptions), UPS beyond, and MGRS to 1 m.
  --lat DEG   geodetic latitude, -90..90 (+north)
  --lon DEG   longitude, -360..360 (+east)
  --json      print {"utm": {"zone", "hemisphere", "easting_m", "northing_m"}} or
              {"ups": {"hemisphere", "easting_m", "northing_m"}}, plus "mgrs", "lat_deg", "lon_deg",
              "convergence_deg" (grid north from true north, +clockwise) and "scale"
)";

int run_convert(std::span<const std::string> args, std::ostream& out) {
  const Options opt(args, {"lat", "lon"}, {"json"});
  opt.max_positional(0);
  const double lat = opt.number("lat", -90, 90);
  const double lon = opt.number("lon", -360, 360);
  const auto g = gridref::to_grid(lat, lon);
  const char* hemisphere = g.northern ? "N" : "S";  // JSON only: "14N" would read as an MGRS band

  if (opt.flag("json")) {
    nlohmann::ordered_json j;
    j["lat_deg"] = lat;
    j["lon_deg"] = lon;
    nlohmann::ordered_json grid;
    if (!g.ups) grid["zone"] = g.zone;
    grid["hemisphere"] = hemisphere;
    grid["easting_m"] = g.easting_m;
    grid["northing_m"] = g.northing_m;
    j[g.ups ? "ups" : "utm"] = grid;
    j["mgrs"] = g.mgrs;
    j["convergence_deg"] = g.convergence_deg;
    j["scale"] = g.scale;
    out << j.dump() << "\n";
    return 0;
  }
  out << std::fixed << std::setprecision(2);
  if (g.ups) {
    out << "UPS   " << (g.northern ? "north" : "south") << "  E " << g.easting_m << " m  N "
        << g.northing_m << " m\n";
  } else {
    out << "UTM   zone " << g.zone << (g.northern ? " north" : " south") << "  E " << g.easting_m << " m  N " << g.northing_m
        << " m\n";
  }
  out << "MGRS  " << g.mgrs << "\n"
      << std::setprecision(4) << "grid convergence " << g.convergence_deg << " °, scale "
      << std::setprecision(6) << g.scale << "\n";
  return 0;
}

}  // namespace plans::plansctl
