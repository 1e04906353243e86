// POST /api/v1/calibration/magnetic and /api/v1/calibration/survey: the calibration drives
// (daemon/core/calibration_drive.hpp) as the operator runs them, on the filter thread. An accepted
// stop is stored (storage's calibration table, with an event) and applied to the running filter in
// the same call, so what the answer says is what the filter uses. Answers: 200 with the result; 409
// for a command the procedure cannot take now (start twice, stop without start, no filter yet); 422
// for a drive whose data the fit refuses, with the reason and the diagnostics, nothing stored or
// applied; 503 when the filter thread does not answer within 2 s.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <limits>

#include "api/endpoints.hpp"
#include "api/server.hpp"
#include "api/time.hpp"
#include "daemon/core/calibration_drive.hpp"
#include "daemon/plansd/operator.hpp"
#include "daemon/plansd/persistence.hpp"

namespace plans::plansd {

namespace {

using api::ApiReply;
using api::Json;
using geodesy::deg;

constexpr auto kFilterWait = std::chrono::seconds(2);

// A number for JSON, null when it was not computed (NaN).
Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
Json degrees(double rad) { return number(rad / deg); }

ApiReply refused(int status, const std::string& why) { return ApiReply(status, Json{{"error", why}}); }

// Runs f on the filter thread; DriveRefused becomes 409.
template <class F>
ApiReply on_filter(OperatorContext& ctx, F f) {
  auto future = ctx.filter.call([f = std::move(f)](daemon::FilterCore& core) -> ApiReply {
    try {
      return f(core);
    } catch (const daemon::DriveRefused& e) {
      return refused(409, e.what());
    }
  });
  if (future.wait_for(kFilterWait) != std::future_status::ready) {
    throw api::ApiError(503, "the filter thread did not answer within 2 s");
  }
  try {
    return future.get();
  } catch (const std::runtime_error& e) {
    throw api::ApiError(503, e.what());  // the filter has stopped
  }
}

storage::UtcTime obtained_now(const daemon::FilterCore& core) {
  if (const auto utc = core.utc_now()) return std::chrono::floor<std::chrono::microseconds>(*utc);
  return std::chrono::floor<std::chrono::microseconds>(std::chrono::system_clock::now());
}

// The head of every stop's answer; the drive's own keys follow.
Json stop_answer(bool accepted, const char* method) {
  return Json{{"action", "stop"}, {"accepted", accepted}, {"method", method}};
}

Json magnetic_json(const daemon::MagneticDriveResult& r) {
  const auto& f = r.fit;
  Json j = stop_answer(f.accepted(), "swing");
  j["kind"] = "magnetic";
  if (f.deviation) {
    const auto& d = *f.deviation;
    j["coefficients_deg"] = {{"c0", d.c0_rad / deg}, {"a1", d.a1_rad / deg}, {"b1", d.b1_rad / deg},
                             {"a2", d.a2_rad / deg}, {"b2", d.b2_rad / deg}};
    j["misalignment_deg"] = d.misalignment_rad() / deg;
    j["hard_iron"] = {{"amplitude_deg", d.hard_iron().amplitude_rad / deg}, {"phase_deg", d.hard_iron().phase_rad / deg}};
    j["soft_iron"] = {{"amplitude_deg", d.soft_iron().amplitude_rad / deg}, {"phase_deg", d.soft_iron().phase_rad / deg}};
  }
  j["site"] = {{"lat_deg", r.site_lat_deg}, {"lon_deg", r.site_lon_deg}};
  j["site_declination_deg"] = r.declination_rad / deg;
  j["residual_rms_deg"] = degrees(f.residual_rms_rad);
  j["max_abs_residual_deg"] = degrees(f.max_abs_residual_rad);
  const auto& s = f.coefficient_sigma_rad;
  if (f.deviation) {
    j["coefficient_sigma_deg"] = {{"c0", s[0] / deg}, {"a1", s[1] / deg}, {"b1", s[2] / deg},
                                  {"a2", s[3] / deg}, {"b2", s[4] / deg}};
  }
  j["min_heading_slope"] = number(f.min_heading_slope);
  j["coverage"] = {{"samples", f.sample_count}, {"bins_filled", r.bins_filled}, {"bins", 36},
                   {"empty_sectors", f.empty_sectors}, {"largest_gap_deg", f.largest_gap_rad / deg}};
  j["duration_s"] = r.duration_s;
  return j;
}

Json survey_json(const daemon::SurveyDriveResult& r) {
  const auto& f = r.fit;
  Json j = stop_answer(r.accepted(), "survey drive");
  if (f.correction) {
    j["scale_ratio"] = f.correction->scale_ratio;
    j["metres_per_pulse"] = {{"old", r.old_metres_per_pulse}, {"new", r.new_metres_per_pulse}};
    j["misalignment_deg"] = {{"measured", f.correction->misalignment_rad / deg},
                             {"old", r.old_misalignment_rad / deg}, {"new", r.new_misalignment_rad / deg}};
  }
  j["surveyed_distance_m"] = number(f.surveyed_distance_m);
  j["surveyed_azimuth_deg"] = degrees(f.surveyed_azimuth_rad);
  j["dr_distance_m"] = number(f.dr_distance_m);
  j["dr_azimuth_deg"] = degrees(f.dr_azimuth_rad);
  j["dr_path_length_m"] = number(f.dr_path_length_m);
  j["misclosure_m"] = number(f.misclosure_m);
  j["corrected_misclosure_m"] = number(f.corrected_misclosure_m);
  j["iterations"] = f.iterations;
  j["increments"] = r.increments;
  j["odometer_gaps"] = r.odometer_gaps;
  j["duration_s"] = r.duration_s;
  return j;
}

// Stores a calibration (its row and its `calibration` event) and sends that same event on the live
// stream: what /events keeps is what a stream client sees.
void calibrated(OperatorContext& ctx, const storage::CalibrationRow& row, const std::string& detail) {
  ctx.storage.calibrated(row, detail);
  api::publish_event(ctx.stream, row.obtained, "calibration", "made: " + detail);
}

// The stored form and a line for the log and the event.
ApiReply store_magnetic(OperatorContext& ctx, daemon::FilterCore& core, const daemon::MagneticDriveResult& r) {
  Json j = magnetic_json(r);
  j["stored"] = j["applied"] = r.fit.accepted();
  if (!r.fit.accepted()) {
    j["error"] = r.fit.error;
    return ApiReply(422, std::move(j));
  }
  const auto& d = *r.fit.deviation;
  const storage::CalibrationRow row{storage::CalibrationKind::magnetic,
                                    {d.c0_rad, d.a1_rad, d.b1_rad, d.a2_rad, d.b2_rad, d.site_declination_rad},
                                    obtained_now(core), "swing"};
  char what[220];
  std::snprintf(what, sizeof what,
                "flux-valve deviation by swing: c0 %.2f, a1 %.2f, b1 %.2f, a2 %.2f, b2 %.2f deg (site declination "
                "%.2f deg), residual %.2f deg over %zu samples",
                d.c0_rad / deg, d.a1_rad / deg, d.b1_rad / deg, d.a2_rad / deg, d.b2_rad / deg,
                d.site_declination_rad / deg, r.fit.residual_rms_rad / deg, r.fit.sample_count);
  calibrated(ctx, row, what);
  ctx.log.notice(std::string("calibration made and applied: ") + what);
  j["obtained"] = api::format_utc(row.obtained);
  return ApiReply(200, std::move(j));
}

ApiReply store_survey(OperatorContext& ctx, daemon::FilterCore& core, const daemon::SurveyDriveResult& r) {
  Json j = survey_json(r);
  j["stored"] = j["applied"] = r.accepted();
  if (!r.accepted()) {
    j["error"] = r.fit.error;
    return ApiReply(422, std::move(j));
  }
  const auto when = obtained_now(core);
  char what[220];
  std::snprintf(what, sizeof what,
                "by survey drive over %.0f m: odometer scale %.6f m/pulse (ratio %.5f), gyro misalignment %.3f deg "
                "(%+.3f deg)",
                r.fit.surveyed_distance_m, r.new_metres_per_pulse, r.fit.correction->scale_ratio,
                r.new_misalignment_rad / deg, r.fit.correction->misalignment_rad / deg);
  calibrated(ctx, {storage::CalibrationKind::odometer_scale, {r.new_metres_per_pulse}, when, "survey drive"},
                 std::string("odometer scale ") + what);
  calibrated(ctx, {storage::CalibrationKind::gyro_misalignment, {r.new_misalignment_rad}, when, "survey drive"},
                 std::string("gyro misalignment ") + what);
  ctx.log.notice(std::string("calibration made and applied ") + what);
  j["obtained"] = api::format_utc(when);
  return ApiReply(200, std::move(j));
}

ApiReply magnetic(OperatorContext& ctx, const api::ApiRequest& request) {
  const Json body = api::json_body(request);
  api::Fields fields(body);
  const std::string action = fields.choice("action", {"start", "stop", "cancel"});
  fields.done();
  return on_filter(ctx, [&ctx, action](daemon::FilterCore& core) -> ApiReply {
    if (action == "start") {
      const auto s = daemon::start_magnetic_drive(core);
      ctx.log.notice("calibration: magnetic swing started");
      return ApiReply(200, Json{{"action", "start"},
                                {"collecting", true},
                                {"site", {{"lat_deg", s.site_lat_deg}, {"lon_deg", s.site_lon_deg}}},
                                {"site_declination_deg", s.declination_rad / deg}});
    }
    if (action == "cancel") {
      const auto samples = core.calibration_drive().magnetic_samples();
      daemon::cancel_magnetic_drive(core);
      ctx.log.notice("calibration: magnetic swing cancelled");
      return ApiReply(200, Json{{"action", "cancel"}, {"collecting", false}, {"discarded_samples", samples}});
    }
    return store_magnetic(ctx, core, daemon::stop_magnetic_drive(core));
  });
}

ApiReply survey(OperatorContext& ctx, const api::ApiRequest& request) {
  const Json body = api::json_body(request);
  api::Fields fields(body);
  const std::string action = fields.choice("action", {"start", "stop", "cancel"});
  double lat = 0, lon = 0;
  if (action != "cancel") {
    lat = fields.number("lat_deg", -90, 90);
    lon = fields.number("lon_deg", -180, 180);
  }
  fields.done();
  return on_filter(ctx, [&ctx, action, lat, lon](daemon::FilterCore& core) -> ApiReply {
    if (action == "start") {
      daemon::start_survey_drive(core, lat, lon);
      ctx.log.notice("calibration: survey drive started");
      return ApiReply(200, Json{{"action", "start"}, {"collecting", true}, {"start", {{"lat_deg", lat}, {"lon_deg", lon}}}});
    }
    if (action == "cancel") {
      core.calibration_drive().cancel_survey();
      ctx.log.notice("calibration: survey drive cancelled");
      return ApiReply(200, Json{{"action", "cancel"}, {"collecting", false}});
    }
    return store_survey(ctx, core, daemon::stop_survey_drive(core, lat, lon));
  });
}

}  // namespace

void add_calibration_drive_endpoints(api::ApiServer& server, OperatorContext& context) {
  OperatorContext* ctx = &context;
  server.add({"/api/v1/calibration/magnetic",
              {{"POST", [ctx](const api::ApiRequest& r) { return magnetic(*ctx, r); }}},
              api::kMaxJsonBody});
  server.add({"/api/v1/calibration/survey",
              {{"POST", [ctx](const api::ApiRequest& r) { return survey(*ctx, r); }}},
              api::kMaxJsonBody});
}

}  // namespace plans::plansd
