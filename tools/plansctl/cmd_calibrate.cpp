// plansctl calibrate: the calibration drives on a running plansd (POST /api/v1/calibration/magnetic
// and /survey). `plansctl calibration` (cmd_calibration.cpp) is the database's record of them.
#include <cstdio>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "tools/cli/args.hpp"
#include "tools/plansctl/client.hpp"
#include "tools/plansctl/commands.hpp"

namespace plans::plansctl {

using cli::Options;
using cli::UsageError;

const char* const calibrate_help = R"(usage: plansctl calibrate magnetic start|stop|cancel [--url URL] [--token-file FILE] [--json]
       plansctl calibrate survey start|stop --lat DEG --lon DEG [--url URL] [--token-file FILE] [--json]
       plansctl calibrate survey cancel [--url URL] [--token-file FILE] [--json]

Runs a calibration drive on a running plansd (docs/operations.md, "Calibration drives"). At the stop
plansd fits the calibration, stores it in its database (with an event) and applies it at once; a
drive the data cannot support is refused with the reason (nothing stored or applied: drive again).
Run the survey first: the swing measures the flux valve against the gyro, so the gyro's
misalignment should be calibrated before it.

  magnetic start   begin the swing: then drive one or two slow full circles (≈ 3°/s, 2–5 m/s) on
                   level ground away from iron (buildings, vehicles, power lines)
  magnetic stop    fit the flux valve's 5-term deviation curve (report §3.2.2) against the gyro,
                   with the declination of the magnetic model at the site; prints the coefficients,
                   the residual and the coverage of headings (36 10° bins, largest gap)
  magnetic cancel  discard the swing
  survey start     at the first surveyed point, vehicle stopped: --lat/--lon of that point
  survey stop      at the second, ≥ 1 km away by a straight drive, vehicle stopped: its --lat/--lon;
                   prints the odometer scale (m/pulse, old and new) and the gyro misalignment
  survey cancel    discard the drive
  --lat DEG, --lon DEG  the surveyed point, WGS84 degrees (+north, +east)
  --url URL         the API, http://HOST[:PORT][/PREFIX] (default http://127.0.0.1:8947)
  --token-file FILE the API token for writes (default /etc/plans/api-token)
  --json            print the server's JSON answer
Exit status 0 done; 1 when plansd cannot be reached, refuses the command (e.g. stop without start:
409) or refuses the drive (422: the reason is printed); 2 bad usage.
)";

namespace {

using Json = nlohmann::ordered_json;

std::string fixed(const Json& j, const char* key, int decimals) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, j[key].get<double>());
  return buf;
}

void print_magnetic(const Json& j, std::ostream& out) {
  if (j.value("action", "") == "start") {
    out << "magnetic swing started at " << fixed(j["site"], "lat_deg", 6) << ", " << fixed(j["site"], "lon_deg", 6)
        << " (declination " << fixed(j, "site_declination_deg", 2) << "°): drive one or two slow full circles, then "
        << "'plansctl calibrate magnetic stop'\n";
    return;
  }
  if (j.value("action", "") == "cancel") {
    out << "magnetic swing cancelled (" << j.value("discarded_samples", 0) << " samples discarded)\n";
    return;
  }
  const auto& c = j["coefficients_deg"];
  out << "flux-valve deviation (deg): c0 " << fixed(c, "c0", 3) << "  a1 " << fixed(c, "a1", 3) << "  b1 "
      << fixed(c, "b1", 3) << "  a2 " << fixed(c, "a2", 3) << "  b2 " << fixed(c, "b2", 3) << "\n"
      << "hard iron " << fixed(j["hard_iron"], "amplitude_deg", 2) << "°, soft iron "
      << fixed(j["soft_iron"], "amplitude_deg", 2) << "°, misalignment " << fixed(j, "misalignment_deg", 2)
      << "°; site declination " << fixed(j, "site_declination_deg", 2) << "°\n"
      << "residual " << fixed(j, "residual_rms_deg", 3) << "° RMS (max " << fixed(j, "max_abs_residual_deg", 3)
      << "°); " << j["coverage"].value("samples", 0) << " samples, " << j["coverage"].value("bins_filled", 0)
      << "/36 10° bins, largest gap " << fixed(j["coverage"], "largest_gap_deg", 1) << "°\n"
      << "stored and applied (" << j.value("obtained", "") << ")\n";
}

void print_survey(const Json& j, std::ostream& out) {
  if (j.value("action", "") == "start") {
    out << "survey drive started at " << fixed(j["start"], "lat_deg", 6) << ", " << fixed(j["start"], "lon_deg", 6)
        << ": drive straight ≥ 1 km to the second surveyed point, stop there, then "
        << "'plansctl calibrate survey stop --lat .. --lon ..'\n";
    return;
  }
  if (j.value("action", "") == "cancel") {
    out << "survey drive cancelled\n";
    return;
  }
  out << "odometer scale " << fixed(j["metres_per_pulse"], "new", 6) << " m/pulse (was "
      << fixed(j["metres_per_pulse"], "old", 6) << ", ratio " << fixed(j, "scale_ratio", 5) << ")\n"
      << "gyro misalignment " << fixed(j["misalignment_deg"], "new", 3) << "° (was "
      << fixed(j["misalignment_deg"], "old", 3) << ", measured " << fixed(j["misalignment_deg"], "measured", 3)
      << ")\n"
      << "surveyed " << fixed(j, "surveyed_distance_m", 1) << " m, DR " << fixed(j, "dr_distance_m", 1)
      << " m; misclosure " << fixed(j, "misclosure_m", 2) << " m → " << fixed(j, "corrected_misclosure_m", 3)
      << " m\n"
      << "stored and applied (" << j.value("obtained", "") << ")\n";
}

}  // namespace

int run_calibrate(std::span<const std::string> args, std::ostream& out) {
  const Options opt(args, {"url", "token-file", "lat", "lon"}, {"json"});
  opt.max_positional(2);
  if (opt.positional().size() < 2) throw UsageError("expected 'magnetic start|stop|cancel' or 'survey start|stop|cancel'");
  const std::string& what = opt.positional()[0];
  const std::string& action = opt.positional()[1];
  if (what != "magnetic" && what != "survey") throw UsageError("expected magnetic or survey, got '" + what + "'");
  if (action != "start" && action != "stop" && action != "cancel") {
    throw UsageError("expected start, stop or cancel, got '" + action + "'");
  }
  Json body{{"action", action}};
  const bool needs_point = what == "survey" && action != "cancel";
  if (needs_point) {
    if (!opt.has("lat") || !opt.has("lon")) throw UsageError("survey " + action + " needs --lat and --lon of the surveyed point");
    body["lat_deg"] = opt.number("lat", -90, 90);
    body["lon_deg"] = opt.number("lon", -180, 180);
  } else if (opt.has("lat") || opt.has("lon")) {
    throw UsageError("--lat/--lon belong to 'survey start' and 'survey stop'");
  }
  ApiClient client(parse_api_url(opt.value("url").value_or(kDefaultApiUrl)));
  const std::string token_file = opt.value("token-file").value_or(kDefaultTokenFile);
  client.set_token(read_token(token_file), token_file);
  const Json answer = client.send("POST", "/api/v1/calibration/" + what, &body);
  if (opt.flag("json")) {
    out << answer.dump(2) << "\n";
  } else if (what == "magnetic") {
    print_magnetic(answer, out);
  } else {
    print_survey(answer, out);
  }
  return 0;
}

}  // namespace plans::plansctl
