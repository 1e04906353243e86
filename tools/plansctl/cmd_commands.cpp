// plansctl fix, start, mode: the operator's commands into a running plansd (POST /api/v1/fix,
// /start, /mode, /dg-reset), with the API token (--token-file).
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "tools/cli/args.hpp"
#include "tools/plansctl/client.hpp"
#include "tools/plansctl/commands.hpp"

namespace plans::plansctl {

const char* const fix_help = R"(usage: plansctl fix (--lat DEG --lon DEG | --mgrs REF) --sigma M [--time ISO] [options]

A manual position fix: the vehicle is (or was, at --time) at a known point. plansd gates it like any
fix (the chi-squared test) and answers whether it was accepted, its test ratio (<= 1 passes) and its
innovation (fix minus the filter's estimate). Before the filter has a position, a fix starts it.
  --lat DEG, --lon DEG  the point, WGS84 degrees (+north, +east)
  --mgrs REF            or the point as an MGRS reference (e.g. 33UXP0500011000)
  --sigma M             the point's 1-sigma horizontal error, m (1..10000)
  --time ISO            when the vehicle was there (ISO 8601 UTC; default now); not in the future,
                        not older than the filter can go back to (its answer says how far)
  --url URL             the API (default http://127.0.0.1:8947)
  --token-file FILE     the API token (default /etc/plans/api-token)
  --json                print the server's JSON answer
Exit status: 0 accepted, 1 rejected or failed, 2 bad usage.
)";

const char* const start_help = R"(usage: plansctl start --lat DEG --lon DEG --height M [--heading DEG] [options]

The start position (and heading) before the first fix: the filter starts there at once. Once it
navigates this is refused (409): give a known position as a manual fix instead (plansctl fix).
  --lat DEG, --lon DEG  WGS84 degrees
  --height M            above mean sea level, m
  --heading DEG         true heading, degrees clockwise from north (used in directional-gyro mode;
                        a gyrocompass gives its own heading)
  --url URL, --token-file FILE, --json   as for plansctl fix
)";

const char* const mode_help = R"(usage: plansctl mode [--gyro gyrocompass|directional|unit] [--odometer-invalid on|off] [options]
       plansctl mode dg-reset [options]

The filter's modes. Without a change, shows them (GET /api/v1/mode).
  --gyro MODE              the operator's gyro mode, kept whatever the unit reports; unit: follow
                           the unit again. Above the DG fallback latitude (80 deg) the filter runs
                           directional whatever is asked, and says so.
  --odometer-invalid on|off  odometer-invalid mode (drifting ice, swimming): the odometer's pulses
                           are not used; position fixes carry the position
  dg-reset                 a directional-gyro reset now (refused in gyrocompass mode)
  --url URL, --token-file FILE, --json   as for plansctl fix
)";

namespace {

using cli::Options;
using cli::UsageError;
using Json = nlohmann::ordered_json;

ApiClient writer(const Options& opt) {
  ApiClient c(parse_api_url(opt.value("url").value_or(kDefaultApiUrl)));
  const std::string file = opt.value("token-file").value_or(kDefaultTokenFile);
  c.set_token(read_token(file), file);
  return c;
}

std::string text(const Json& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return "-";
  return j[key].is_string() ? j[key].get<std::string>() : j[key].dump();
}

void print_modes(const Json& m, std::ostream& out) {
  out << "gyro mode " << text(m, "gyro_mode") << " (operator: " << text(m, "operator_gyro_mode") << ")"
      << (m.value("dg_fallback", false) ? ", DG fallback by latitude" : "") << "\n"
      << "odometer " << (m.value("odometer_invalid", false) ? "invalid" : "valid") << ", DG resets "
      << text(m, "dg_resets") << "\n";
  if (const std::string note = m.value("note", std::string()); !note.empty()) out << note << "\n";
}

}  // namespace

int run_fix(std::span<const std::string> args, std::ostream& out) {
  const Options opt(args, {"url", "token-file", "lat", "lon", "mgrs", "sigma", "time"}, {"json"});
  opt.max_positional(0);
  Json body;
  if (opt.has("mgrs")) {
    if (opt.has("lat") || opt.has("lon")) throw UsageError("give either --mgrs or --lat and --lon, not both");
    body["mgrs"] = *opt.value("mgrs");
  } else {
    body["lat_deg"] = opt.number("lat", -90, 90);
    body["lon_deg"] = opt.number("lon", -180, 180);
  }
  body["sigma_m"] = opt.number("sigma", 1, 10000);
  if (opt.has("time")) body["time"] = *opt.value("time");
  const Json r = writer(opt).send("POST", "/api/v1/fix", &body);
  if (opt.flag("json")) {
    out << r.dump() << "\n";
  } else if (r.value("started", false)) {
    out << "accepted: the fix started the filter\n";
  } else {
    out << (r.value("accepted", false) ? "accepted" : "rejected") << ": test ratio " << text(r, "test_ratio")
        << ", innovation north " << text(r, "innovation_north_m") << " m, east " << text(r, "innovation_east_m")
        << " m" << (text(r, "reason").empty() ? "" : " (" + text(r, "reason") + ")") << "\n";
  }
  return r.value("accepted", false) ? 0 : 1;
}

int run_start(std::span<const std::string> args, std::ostream& out) {
  const Options opt(args, {"url", "token-file", "lat", "lon", "height", "heading"}, {"json"});
  opt.max_positional(0);
  Json body;
  body["lat_deg"] = opt.number("lat", -90, 90);
  body["lon_deg"] = opt.number("lon", -180, 180);
  body["height_m"] = opt.number("height", -500, 9000);
  if (const auto h = opt.optional_number("heading", 0, 360)) body["heading_deg"] = *h;
  const Json r = writer(opt).send("POST", "/api/v1/start", &body);
  if (opt.flag("json")) {
    out << r.dump() << "\n";
  } else {
    out << (r.value("started", false) ? "started" : "start kept: the filter starts at its first input") << "\n";
    if (!r.value("note", std::string()).empty()) out << r.value("note", std::string()) << "\n";
  }
  return 0;
}

int run_mode(std::span<const std::string> args, std::ostream& out) {
  const Options opt(args, {"url", "token-file", "gyro", "odometer-invalid"}, {"json"});
  opt.max_positional(1);
  Json r;
  if (!opt.positional().empty()) {
    if (opt.positional()[0] != "dg-reset") throw UsageError("unexpected argument '" + opt.positional()[0] + "' (expected dg-reset)");
    if (opt.has("gyro") || opt.has("odometer-invalid")) throw UsageError("dg-reset takes no --gyro or --odometer-invalid");
    const Json empty = Json::object();
    r = writer(opt).send("POST", "/api/v1/dg-reset", &empty);
  } else if (opt.has("gyro") || opt.has("odometer-invalid")) {
    Json body;
    if (const auto g = opt.value("gyro")) {
      if (*g != "gyrocompass" && *g != "directional" && *g != "unit") {
        throw UsageError("--gyro: '" + *g + "' is not gyrocompass, directional or unit");
      }
      body["gyro_mode"] = *g;
    }
    if (const auto o = opt.value("odometer-invalid")) {
      if (*o != "on" && *o != "off") throw UsageError("--odometer-invalid: '" + *o + "' is not on or off");
      body["odometer_invalid"] = *o == "on";
    }
    r = writer(opt).send("POST", "/api/v1/mode", &body);
  } else {
    r = ApiClient(parse_api_url(opt.value("url").value_or(kDefaultApiUrl))).get("/api/v1/mode");
  }
  if (opt.flag("json")) {
    out << r.dump() << "\n";
  } else {
    print_modes(r, out);
  }
  return 0;
}

}  // namespace plans::plansctl
