// The gpsd JSON protocol (gpsd_json(5), protocol 3.14 as gpsd 3.22 speaks it) without sockets: the
// objects plansd sends and the request lines it reads. Pure functions, no I/O, no clock.
//
// Objects are one line of JSON each, ended by CR LF as gpsd sends them (python3-gps expects the
// "}\r\n"). gpsd never sends null: an unknown value is left out, never 0.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "bus/snapshot.hpp"
#include "outputs/fix.hpp"

namespace plans::outputs::gpsd {

using Json = nlohmann::ordered_json;

inline constexpr int kProtoMajor = 3;
inline constexpr int kProtoMinor = 14;    // gpsd 3.22's
inline constexpr const char* kDevice = "plansd";  // the one device's path: the fused solution
inline constexpr const char* kDriver = "PLANS";

// What a client asked for with ?WATCH (gpsd's watch policy, the parts plansd serves).
struct Watch {
  bool enable = false;  // stream reports
  bool json = false;    // as JSON objects (TPV, ATT)
  bool nmea = false;    // as NMEA 0183 sentences (the [nmea_out] ones)
};

// {"class":"VERSION","release":release,"rev":rev,"proto_major":3,"proto_minor":14}
Json version(std::string_view release, std::string_view rev);
// {"class":"DEVICE","path":"plansd","driver":"PLANS","activated":time,"flags":1,"native":0,"cycle":1.0}
// (flags 1: gpsd's SEEN_GPS; activated left out without a time).
Json device(const std::optional<bus::UtcTime>& activated);
// {"class":"DEVICES","devices":[device]}
Json devices(const std::optional<bus::UtcTime>& activated);
// {"class":"WATCH","enable","json","nmea","raw":0,"scaled":false,"timing":false,"split24":false,"pps":false}
Json watch(const Watch& w);
// TPV: class, device, mode (1 no fix; 3 with a height, 2 without), status (6 GNSS-aided dead reckoning,
// 5 dead reckoning only), time, lat, lon, altMSL, track, speed (m/s), epx, epy (1.96σ east,
// north), eph (circular 95 %), epv (1.96σ height), all metres. Without a valid fix: class, device,
// mode 1 and time when known.
Json tpv(const OutputFix& f);
// ATT: class, device, time, heading (true, degrees [0, 360)); null without a valid fix.
std::optional<Json> att(const OutputFix& f);
// {"class":"POLL","time","active":1,"tpv":[tpv],"sky":[]} (no satellites: the fix is fused, not
// measured); active 0 and empty arrays before the first snapshot.
Json poll(const OutputFix& f, bool have_snapshot);
// {"class":"ERROR","message":...}
Json error(std::string_view message);

// One object as a line: compact JSON + CR LF.
std::string line(const Json& j);

// One command of a request line: "?NAME;" or "?NAME={json};".
struct Command {
  std::string name;           // VERSION, WATCH, POLL, DEVICES, DEVICE, ...
  std::optional<Json> argument;  // the JSON object after '=', if any
};
struct Parsed {
  std::vector<Command> commands;
  std::optional<std::string> error;  // what was wrong, for an ERROR object (the rest is dropped)
};
// A request line (without its line end). A line that does not start with '?' is not a request and
// gives nothing (gpsd ignores it too).
Parsed parse_request(std::string_view line);

// The watch after a ?WATCH argument: only the keys given change (gpsd's behaviour); enable:true with
// neither json nor nmea given turns json on. Keys of the wrong type are an error.
std::optional<std::string> apply_watch(Watch& w, const Json& argument);

}  // namespace plans::outputs::gpsd
