#include "outputs/gpsd_json.hpp"

#include <cctype>
#include <cmath>

#include "api/time.hpp"

namespace plans::outputs::gpsd {

namespace {

// gpsd never sends null: a value that is not finite is left out.
void put(Json& j, const char* key, double v) {
  if (std::isfinite(v)) j[key] = v;
}

}  // namespace

Json version(std::string_view release, std::string_view rev) {
  return Json{{"class", "VERSION"}, {"release", release}, {"rev", rev}, {"proto_major", kProtoMajor},
              {"proto_minor", kProtoMinor}};
}

Json device(const std::optional<bus::UtcTime>& activated) {
  Json d{{"class", "DEVICE"}, {"path", kDevice}, {"driver", kDriver}};
  if (activated) d["activated"] = api::format_utc(*activated);
  d["flags"] = 1;
  d["native"] = 0;
  d["cycle"] = 1.0;
  return d;
}

Json devices(const std::optional<bus::UtcTime>& activated) {
  return Json{{"class", "DEVICES"}, {"devices", Json::array({device(activated)})}};
}

Json watch(const Watch& w) {
  return Json{{"class", "WATCH"}, {"enable", w.enable}, {"json", w.json},   {"nmea", w.nmea},
              {"raw", 0},         {"scaled", false},    {"timing", false}, {"split24", false},
              {"pps", false}};
}

Json tpv(const OutputFix& f) {
  Json j{{"class", "TPV"}, {"device", kDevice}};
  const bool height = f.valid && std::isfinite(f.height_msl_m);
  j["mode"] = !f.valid ? 1 : height ? 3 : 2;
  if (f.valid) j["status"] = f.gnss_aided ? 6 : 5;
  if (f.time) j["time"] = api::format_utc(*f.time);
  if (!f.valid) return j;
  j["lat"] = f.lat_deg;
  j["lon"] = f.lon_deg;
  if (height) j["altMSL"] = f.height_msl_m;
  put(j, "track", f.track_deg);
  put(j, "speed", f.speed_mps);
  put(j, "epx", k95OneAxis * f.sigma_east_m);
  put(j, "epy", k95OneAxis * f.sigma_north_m);
  put(j, "eph", k95Circular * std::sqrt((f.sigma_north_m * f.sigma_north_m + f.sigma_east_m * f.sigma_east_m) / 2));
  if (height) put(j, "epv", k95OneAxis * f.sigma_height_m);
  return j;
}

std::optional<Json> att(const OutputFix& f) {
  if (!f.valid) return std::nullopt;
  Json j{{"class", "ATT"}, {"device", kDevice}};
  if (f.time) j["time"] = api::format_utc(*f.time);
  j["heading"] = f.heading_deg;
  return j;
}

Json poll(const OutputFix& f, bool have_snapshot) {
  Json j{{"class", "POLL"}};
  if (f.time) j["time"] = api::format_utc(*f.time);
  j["active"] = have_snapshot ? 1 : 0;
  j["tpv"] = have_snapshot ? Json::array({tpv(f)}) : Json::array();
  j["sky"] = Json::array();
  return j;
}

Json error(std::string_view message) { return Json{{"class", "ERROR"}, {"message", message}}; }

std::string line(const Json& j) {
  return j.dump(-1, ' ', false, Json::error_handler_t::replace) + "\r\n";
}

Parsed parse_request(std::string_view text) {
  Parsed out;
  std::size_t i = 0;
  const auto skip = [&] {
    while (i < text.size() && (text[i] == ';' || std::isspace(static_cast<unsigned char>(text[i])))) ++i;
  };
  skip();
  if (i >= text.size() || text[i] != '?') return out;
  while (i < text.size()) {
    skip();
    if (i >= text.size()) break;
    if (text[i] != '?') {
      out.error = "Unrecognized request '" + std::string(text.substr(i, 16)) + "'";
      return out;
    }
    ++i;
    const std::size_t name_start = i;
    while (i < text.size() && std::isalpha(static_cast<unsigned char>(text[i]))) ++i;
    Command c;
    c.name = std::string(text.substr(name_start, i - name_start));
    for (char& ch : c.name) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    if (c.name.empty()) {
      out.error = "Unrecognized request '?" + std::string(text.substr(i, 16)) + "'";
      return out;
    }
    if (i < text.size() && text[i] == '=') {
      ++i;
      // The object runs to its matching brace (strings may hold braces).
      const std::size_t start = i;
      int depth = 0;
      bool in_string = false, escaped = false;
      for (; i < text.size(); ++i) {
        const char ch = text[i];
        if (in_string) {
          if (escaped) escaped = false;
          else if (ch == '\\') escaped = true;
          else if (ch == '"') in_string = false;
          continue;
        }
        if (ch == '"') in_string = true;
        else if (ch == '{') ++depth;
        else if (ch == '}' && --depth == 0) {
          ++i;
          break;
        }
        if (depth == 0) break;  // '=' not followed by an object
      }
      Json arg = Json::parse(text.substr(start, i - start), nullptr, false);
      if (depth != 0 || arg.is_discarded() || !arg.is_object()) {
        out.error = "?" + c.name + " argument is not a JSON object";
        return out;
      }
      c.argument = std::move(arg);
    }
    out.commands.push_back(std::move(c));
  }
  return out;
}

std::optional<std::string> apply_watch(Watch& w, const Json& a) {
  for (const auto& [key, value] : a.items()) {
    if ((key == "enable" || key == "json" || key == "nmea" || key == "scaled" || key == "timing" ||
         key == "split24" || key == "pps") &&
        !value.is_boolean()) {
      return "?WATCH: " + key + " must be true or false";
    }
  }
  const bool json_given = a.contains("json"), nmea_given = a.contains("nmea");
  if (a.contains("enable")) w.enable = a["enable"].get<bool>();
  if (json_given) w.json = a["json"].get<bool>();
  if (nmea_given) w.nmea = a["nmea"].get<bool>();
  if (w.enable && !json_given && !nmea_given && !w.nmea) w.json = true;
  return std::nullopt;
}

}  // namespace plans::outputs::gpsd
