// The JSON documents of the API (docs/interfaces.md, "HTTP/JSON API"), built from the filter's snapshot.
// Pure functions: no I/O, no clock. Keys are the contract's; keys beyond it are additions (allowed
// by the contract) and are listed with each function. Numbers that are not finite are written as
// null.
#pragma once

#include <string_view>

#include <nlohmann/json.hpp>

#include "api/records.hpp"
#include "api/track.hpp"
#include "bus/snapshot.hpp"
#include "filter/navigator.hpp"

namespace plans::api {

// Objects keep their keys in the order written, so a human reading the output sees the contract's.
using Json = nlohmann::ordered_json;

// GET /api/v1/position:
//   time         ISO 8601 UTC with milliseconds ("2026-01-02T03:04:05.678Z"); null until UTC is
//                known
//   lat_deg      geodetic WGS84, +north;  lon_deg  [-180, 180), +east
//   height_m     above mean sea level
//   heading_deg  [0, 360), +clockwise from true north
//   speed_mps, speed_kmh  over ground
//   sigma        {north_m, east_m, height_m, heading_deg}: 1σ
//   utm          {zone, hemisphere "N"|"S", easting_m, northing_m} between 80°S and 84°N, else
//   ups          {hemisphere, easting_m, northing_m}; neither if the position is not finite
//   gyro_mode    name(GyroMode);  status "ok"|"degraded"|"fault"
//   last_fix_age_s  s since the last accepted position fix, null if none
// Additions: mgrs (1 m), vn_mps, ve_mps (velocity north/east).
Json position_json(const bus::Snapshot& s);

// GET /api/v1/state: time, states (bus::kStateNames), x [8] in those units, P [[8×8]] row-major, in
// the squares of those units, gyro_mode. Addition: bus_time_s (the filter's monotonic clock, s).
Json state_json(const bus::Snapshot& s);

// GET /api/v1/health: status, sensors {odometer, gyro, fluxvalve, mag3, attitude, baro, receiver:
// {last_age_s (null if never heard), rate_hz, frames, errors}}. Additions: time, problems
// [strings], bus {delivered, overflow, reordered, late}, fusion {map_baro, …: {accepted, rejected,
// last_innovation, last_test_ratio}}, inputs {odometer, gyro, magnetic, baro, gnss: {last_s,
// stale}} (the navigator's view, last_s on the filter clock), links {can, receiver: {state, connects,
// losses, kernel_drops, write_drops}, gpsd_out, nmea_out: {state "off"|"listening"|"stopped", port,
// clients, connections, messages_sent, drops, refused}}, gyro_mode, gyro_settled,
// heading_initialised, dg_fallback, magnetic_deweighted, odometer_invalid, no_map, dg_resets;
// during a paced replay (plansd --replay --pace) also replay (replay_json).
Json health_json(const bus::Snapshot& s);
// /health's `replay`: dir, pace, finished, session_s (recorded time fed so far), refused_total, files
// {"can.log", "nmea.log": {lines, refused {reason: count}, refused_total, rejected {reason: count},
// rejected_total}}.
Json replay_json(const bus::ReplayStatus& r);

// One /track point: time (ms), lat_deg, lon_deg, height_m, heading_deg, speed_mps, sigma_north_m,
// sigma_east_m.
Json track_point_json(const TrackPoint& p);
// GET /api/v1/track: {"points": [...]}. Additions: count, and next_since (µs, exact) when the page
// was cut by its limit.
Json track_json(const TrackPage& page);

// The live stream's `fix` (every position fix the filter took, as the fixes table keeps it): time
// (the fix's; null without UTC), source "gnss"|"transit", lat_deg, lon_deg, sigma_m,
// innovation_north_m, innovation_east_m (fix − prediction, m), test_ratio, accepted, reason (empty
// when accepted). Addition: sequence.
Json fix_json(const nav::FixReport& f, const std::optional<bus::UtcTime>& time);
// The live stream's `event` (as the events table keeps it): time, kind (mode_change, dg_reset,
// sensor_fault, sensor_recovery), detail.
Json event_json(const std::optional<bus::UtcTime>& time, std::string_view kind, std::string_view detail);

// {"error": message}
// GET /api/v1/fixes: {"fixes": [{time, source, lat_deg, lon_deg, sigma_m, innovation_north_m,
// innovation_east_m, test_ratio, accepted, reason}], "count", "next_since" (µs, when more follow)};
// unknown numbers (NaN) are null.
Json fix_json(const FixRecord& f);
Json fixes_json(const FixPage& page);
// GET /api/v1/events: {"events": [{time, kind, detail}], "count", "next_since"}.
Json event_json(const EventRecord& e);
Json events_json(const EventPage& page);

Json error_json(std::string_view message);

// The grid forms of a position into j, as /position has them: "utm" {zone, hemisphere "N"|"S",
// easting_m, northing_m} between 80°S and 84°N, else "ups" {hemisphere, easting_m, northing_m}, and
// "mgrs" (1 m). Nothing for a position that is not finite.
void add_grid_forms(Json& j, double lat_deg, double lon_deg);

// Heading in degrees in [0, 360) from any angle in radians, also where 359.9999… would round to 360.
double heading_deg_0_360(double heading_rad);

}  // namespace plans::api
