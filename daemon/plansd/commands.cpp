// The operator's commands into the filter (api/README.md "Operator commands"): POST /api/v1/fix,
// /start, /mode, /dg-reset, and GET /api/v1/calibration. Each command runs on the filter thread
// (FilterThread::call) and is answered when it has run; its fixes and events reach storage and the
// stream through the filter's sinks, as the filter's own do.
#include <chrono>
#include <cmath>
#include <future>

#include "api/endpoints.hpp"
#include "api/time.hpp"
#include "daemon/plansd/commands.hpp"
#include "filter/gridref.hpp"
#include "storage/reader.hpp"
#include "storage/waypoints.hpp"

namespace plans::plansd {

namespace {

using api::ApiError;
using api::ApiReply;
using api::ApiRequest;
using api::Json;
using geodesy::deg;

// The filter thread answers between two rounds (~50 ms); past this it is stuck or stopping.
constexpr std::chrono::seconds kCommandTimeout{2};
// A manual fix's 1σ, m: below 1 m no one marks a point by hand; above 10 km it says nothing.
constexpr double kMinSigma_m = 1.0, kMaxSigma_m = 10000.0;

template <class F>
auto on_filter(OperatorContext& ctx, F f) {
  auto future = ctx.filter.call(std::move(f));
  if (future.wait_for(kCommandTimeout) != std::future_status::ready) {
    throw ApiError(503, "the filter did not answer within 2 s; try again");
  }
  try {
    return future.get();
  } catch (const daemon::CommandRefused& e) {
    throw ApiError(e.why == daemon::CommandRefused::Why::conflict ? 409 : 400, e.what());
  } catch (const std::runtime_error& e) {
    if (std::string_view(e.what()) == "the filter has stopped") throw ApiError(503, e.what());
    throw;
  }
}

Json number_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json mode_json(const daemon::ModeState& m) {
  Json j;
  j["started"] = m.started;
  j["gyro_mode"] = m.started ? Json(nav::name(m.mode)) : Json(nullptr);
  j["operator_gyro_mode"] = m.operator_mode ? Json(nav::name(*m.operator_mode)) : Json(nullptr);
  j["dg_fallback"] = m.dg_fallback;
  j["odometer_invalid"] = m.odometer_invalid;
  j["dg_resets"] = m.dg_resets;
  j["note"] = m.note;
  return j;
}

// {"lat_deg", "lon_deg"} or {"mgrs"}: one of the two, named when both or neither are given.
gridref::LatLon position_of(api::Fields& f) {
  const bool mgrs = f.has("mgrs");
  if (mgrs && (f.has("lat_deg") || f.has("lon_deg"))) api::bad_request("give either mgrs or lat_deg and lon_deg, not both");
  if (!mgrs) return {f.number("lat_deg", -90, 90), f.number("lon_deg", -180, 180)};
  const std::string text = f.string("mgrs", 64);
  try {
    return gridref::from_mgrs(text);
  } catch (const std::invalid_argument& e) {
    api::bad_request("mgrs: " + std::string(e.what()));
  }
}

ApiReply post_fix(OperatorContext& ctx, const ApiRequest& request) {
  const Json body = api::json_body(request);
  api::Fields f(body);
  const gridref::LatLon at = position_of(f);
  daemon::ManualFix fix;
  fix.lat_rad = at.lat_deg * deg, fix.lon_rad = at.lon_deg * deg;
  fix.sigma_m = f.number("sigma_m", kMinSigma_m, kMaxSigma_m);
  if (const auto text = f.optional_string("time", 64)) {
    fix.time = api::parse_utc(*text);
    if (!fix.time) api::bad_request("time: '" + *text + "' is not an ISO 8601 UTC time (e.g. 2026-01-02T03:04:05Z)");
  }
  f.done();
  const auto out = on_filter(ctx, [fix](daemon::FilterCore& core) { return core.manual_fix(fix); });
  Json j;
  j["accepted"] = out.report.accepted;
  j["reason"] = out.report.reason;
  j["test_ratio"] = out.started ? Json(nullptr) : Json(out.report.test_ratio);
  j["innovation_north_m"] = number_or_null(out.report.innovation_north_m);
  j["innovation_east_m"] = number_or_null(out.report.innovation_east_m);
  j["time"] = out.time ? Json(api::format_utc(*out.time)) : Json(nullptr);
  j["lat_deg"] = at.lat_deg;
  j["lon_deg"] = at.lon_deg;
  j["sigma_m"] = fix.sigma_m;
  j["source"] = "manual";
  j["started"] = out.started;
  j["sequence"] = out.report.sequence;
  return {200, j};
}

ApiReply post_start(OperatorContext& ctx, const ApiRequest& request) {
  const Json body = api::json_body(request);
  api::Fields f(body);
  const geodesy::Position p{f.number("lat_deg", -90, 90) * deg, f.number("lon_deg", -180, 180) * deg,
                            f.number("height_m", -500, 9000)};
  const auto heading = f.optional_number("heading_deg", 0, 360);
  f.done();
  const std::optional<double> heading_rad = heading ? std::optional(*heading * deg) : std::nullopt;
  const auto out = on_filter(ctx, [p, heading_rad](daemon::FilterCore& core) { return core.start(p, heading_rad); });
  Json j;
  j["started"] = out.started;
  j["lat_deg"] = p.lat_rad / deg;
  j["lon_deg"] = p.lon_rad / deg;
  j["height_m"] = p.height_m;
  j["heading_deg"] = heading ? Json(*heading) : Json(nullptr);
  j["heading_applied"] = out.heading_applied;
  j["note"] = out.note;
  return {200, j};
}

ApiReply post_mode(OperatorContext& ctx, const ApiRequest& request) {
  const Json body = api::json_body(request);
  api::Fields f(body);
  const auto gyro = f.optional_choice("gyro_mode", {"gyrocompass", "directional", "unit"});
  const auto invalid = f.optional_boolean("odometer_invalid");
  f.done();
  if (!gyro && !invalid) api::bad_request("give gyro_mode and/or odometer_invalid");
  const auto m = on_filter(ctx, [gyro, invalid](daemon::FilterCore& core) {
    daemon::ModeState state = core.mode_state();
    if (gyro) {
      state = core.set_gyro_mode(*gyro == "unit"          ? std::nullopt
                                 : *gyro == "directional" ? std::optional(nav::GyroMode::directional)
                                                          : std::optional(nav::GyroMode::gyrocompass));
    }
    if (invalid) {
      const std::string note = state.note;
      state = core.set_odometer_invalid(*invalid);
      if (state.note.empty()) state.note = note;
    }
    return state;
  });
  // Kept for the next start (a crash or a restart must not end odometer-invalid mode on the ice).
  Json answer = mode_json(m);
  try {
    storage::WaypointStore(ctx.config.storage.database, std::chrono::seconds(2), false)
        .set_operator_modes({m.operator_mode, m.odometer_invalid});
  } catch (const std::exception& e) {
    const std::string note = std::string("in force, but not stored for the next start: ") + e.what();
    ctx.log.warning("mode command " + note);
    answer["note"] = m.note.empty() ? note : m.note + "; " + note;
  }
  return {200, std::move(answer)};
}

ApiReply post_dg_reset(OperatorContext& ctx, const ApiRequest& request) {
  if (!request.body.empty()) {  // nothing to say, but {} is fine
    const Json body = api::json_body(request);
    api::Fields(body).done();
  }
  return {200, mode_json(on_filter(ctx, [](daemon::FilterCore& core) { return core.dg_reset(); }))};
}

ApiReply get_mode(OperatorContext& ctx) {
  return {200, mode_json(on_filter(ctx, [](daemon::FilterCore& core) { return core.mode_state(); }))};
}

Json stored_json(const storage::StoredCalibration& c) {
  Json j;
  j["id"] = c.id;
  j["kind"] = storage::name(c.row.kind);
  j["obtained"] = api::format_utc(c.row.obtained, 6);
  j["method"] = c.row.method;
  j["values"] = c.row.values;  // as stored (storage/rows.hpp): m/pulse, or rad
  return j;
}

// What the navigator applies now: its configuration's calibrations and the odometer scale in use
// (nominal × every folded x̂6).
struct InForce {
  std::optional<calibration::MagneticDeviation> deviation;
  double metres_per_pulse = 0, gyro_misalignment_rad = 0, deviation_residual_rad = 0;
  bool started = false;
};

ApiReply get_calibration(OperatorContext& ctx) {
  const InForce now = on_filter(ctx, [](daemon::FilterCore& core) {
    InForce f;
    const auto* late = core.navigator();
    const nav::NavigatorConfig& c = late ? late->navigator().config() : core.config().filter;
    f.started = late != nullptr;
    f.deviation = c.magnetic_deviation;
    f.metres_per_pulse = late ? late->navigator().dead_reckoner().metres_per_pulse() : c.dr.metres_per_pulse;
    f.gyro_misalignment_rad = c.gyro_misalignment_rad;
    f.deviation_residual_rad = c.deviation_residual_rad;
    return f;
  });
  Json in_force;
  if (now.deviation) {
    const auto& d = *now.deviation;
    in_force["magnetic"] = Json{{"c0_deg", d.c0_rad / deg},         {"a1_deg", d.a1_rad / deg},
                                {"b1_deg", d.b1_rad / deg},         {"a2_deg", d.a2_rad / deg},
                                {"b2_deg", d.b2_rad / deg},         {"declination_deg", d.site_declination_rad / deg},
                                {"residual_deg", now.deviation_residual_rad / deg}};
  } else {
    in_force["magnetic"] = nullptr;
  }
  in_force["odometer_scale"] = Json{{"metres_per_pulse", now.metres_per_pulse}};
  in_force["gyro_misalignment"] = Json{{"misalignment_deg", now.gyro_misalignment_rad / deg}};
  Json history = Json::array();
  try {
    for (const auto& c : storage::Reader(ctx.config.storage.database).calibration_history()) history.push_back(stored_json(c));
  } catch (const storage::StorageError& e) {
    throw ApiError(503, std::string("the calibration history cannot be read: ") + e.what());
  }
  Json j;
  j["started"] = now.started;
  j["in_force"] = in_force;
  j["history"] = history;
  return {200, j};
}

}  // namespace

void add_command_endpoints(api::ApiServer& server, OperatorContext& ctx) {
  auto post = [&](std::string path, ApiReply (*handler)(OperatorContext&, const ApiRequest&)) {
    api::Endpoint e;
    e.pattern = std::move(path);
    e.methods["POST"] = [&ctx, handler](const ApiRequest& r) { return handler(ctx, r); };
    server.add(std::move(e));
  };
  post("/api/v1/fix", post_fix);
  post("/api/v1/start", post_start);
  post("/api/v1/dg-reset", post_dg_reset);
  api::Endpoint mode;
  mode.pattern = "/api/v1/mode";
  mode.methods["POST"] = [&ctx](const ApiRequest& r) { return post_mode(ctx, r); };
  mode.methods["GET"] = [&ctx](const ApiRequest&) { return get_mode(ctx); };
  server.add(std::move(mode));
  api::Endpoint calibration;
  calibration.pattern = "/api/v1/calibration";
  calibration.methods["GET"] = [&ctx](const ApiRequest&) { return get_calibration(ctx); };
  server.add(std::move(calibration));
}

}  // namespace plans::plansd
