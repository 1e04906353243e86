// The operator's commands into the filter (FilterCore's manual_fix, start, set_gyro_mode,
// set_odometer_invalid, dg_reset): run on the filter thread between two rounds, so they change the
// estimate as a measurement does, with no lock on it.
#include <cmath>
#include <cstdio>

#include "daemon/core/filter_core.hpp"

namespace plans::daemon {

namespace {

using geodesy::deg;

// The heading's 1σ an operator's start heading is given: what a person reads off a map or a
// compass on a vehicle (a few degrees), chosen as the navigator's default start heading σ or 2°.
double start_heading_sigma_rad(const nav::NavigatorConfig& c) { return std::max(c.initial_heading_sigma_rad, 2.0 * deg); }

std::string when(const std::optional<bus::UtcTime>& t) { return t ? iso8601(*t) : std::string("(no UTC yet)"); }

}  // namespace

void FilterCore::started() {
  // The gyro heard before the start: its heading is what a start heading is relative to, and its
  // mode the filter's until the operator says otherwise.
  if (gyro_ && gyro_s_) nav_->on_gyro(std::max(*gyro_s_, bus::seconds(*now_)), gyro_->heading_rad, gyro_->mode, gyro_->fault);
  if (operator_mode_) nav_->set_operator_mode(operator_mode_);
  if (odometer_invalid_) nav_->set_odometer_valid(false);
  mode_ = nav_->status().mode;  // the start's mode is no change
}

void FilterCore::after_command() {
  watch(*now_);
  drain_steps();
  if (on_snapshot_) on_snapshot_(snapshot());
}

ManualFixOutcome FilterCore::manual_fix(const ManualFix& fix) {
  using Why = CommandRefused::Why;
  if (!now_) throw CommandRefused(Why::conflict, "the filter has seen no time yet; try again in a second");
  const double now_s = bus::seconds(*now_);
  double t_s = now_s;
  if (fix.time) {
    const auto offset = utc_offset_ ? utc_offset_ : utc_fallback_;
    if (!offset) {
      throw CommandRefused(Why::invalid, "time: the filter has no UTC yet (no receiver time); leave time out to fix now");
    }
    const double given_s = bus::seconds(bus::BusTime(fix.time->time_since_epoch() - *offset));
    if (given_s > now_s + kFutureTolerance_s) {
      throw CommandRefused(Why::invalid, "time: " + iso8601(*fix.time) + " is in the future (the filter's time is " +
                                             when(utc_at(*now_)) + ")");
    }
    t_s = std::min(given_s, now_s);  // within a round of now: now
  }
  ManualFixOutcome out;
  if (!nav_) {
    // The first fix gives the start, as a first GNSS fix does; the filter starts now, there.
    start_at(now_s, {fix.lat_rad, fix.lon_rad, 0.0}, fix.sigma_m);
    out.report = started_by_fix(nav::Fusion::manual, t_s, fix.lat_rad, fix.lon_rad, fix.sigma_m);
    out.started = true;
  } else {
    if (t_s <= nav_->earliest_fix_s()) {
      char why[160];
      std::snprintf(why, sizeof why,
                    "time: %s is older than the filter can go back to (%.0f s ago; it reaches back %.0f s)",
                    iso8601(*fix.time).c_str(), now_s - t_s, now_s - nav_->earliest_fix_s());
      throw CommandRefused(Why::invalid, why);
    }
    nav_->on_manual_fix(t_s, fix.lat_rad, fix.lon_rad, fix.sigma_m);
    out.report = *nav_->last_fix();
  }
  if (out.report.accepted) last_fix_ = *now_;
  out.time = utc_at(bus::bus_time(t_s));
  after_command();
  return out;
}

StartOutcome FilterCore::start(const geodesy::Position& p, std::optional<double> heading_rad) {
  if (nav_) {
    throw CommandRefused(CommandRefused::Why::conflict,
                         "the filter is already navigating: a start position is for before the first fix; "
                         "give a known position as a manual fix, POST /api/v1/fix");
  }
  config_.start = p;
  StartOutcome out;
  if (!now_) {
    if (heading_rad) out.note = "heading_deg: the filter has seen no time yet; the start waits for it, without the heading";
    return out;  // start_if_configured starts it at the first time seen
  }
  start_at(bus::seconds(*now_), p, 0.0);
  out.started = true;
  if (heading_rad) {
    if (nav_->status().mode == nav::GyroMode::directional) {
      nav_->set_heading(*heading_rad, start_heading_sigma_rad(config_.filter));
      out.heading_applied = true;
    } else {
      out.note = "heading_deg not applied: in " + std::string(nav::name(nav_->status().mode)) +
                 " mode the gyrocompass gives the heading";
    }
  }
  char detail[160];
  std::snprintf(detail, sizeof detail, "operator: start at %.6f, %.6f, %.0f m%s", p.lat_rad / deg, p.lon_rad / deg,
                p.height_m, out.heading_applied ? ", heading given" : "");
  event(*now_, CoreEventKind::start_position, detail);
  after_command();
  return out;
}

ModeState FilterCore::mode_state() const {
  ModeState m;
  m.operator_mode = operator_mode_;
  m.odometer_invalid = odometer_invalid_;
  if (!nav_) return m;
  const auto& s = nav_->status();
  m.started = true;
  m.mode = s.mode;
  m.dg_fallback = s.dg_fallback;
  m.odometer_invalid = s.odometer_invalid;
  m.dg_resets = s.dg_resets;
  if (s.dg_fallback && operator_mode_ == nav::GyroMode::gyrocompass) {
    char note[160];
    std::snprintf(note, sizeof note,
                  "directional, not the operator's gyrocompass: above %.0f deg latitude the filter runs DG",
                  config_.filter.dg_fallback_latitude_deg);
    m.note = note;
  }
  return m;
}

ModeState FilterCore::set_gyro_mode(std::optional<nav::GyroMode> mode) {
  operator_mode_ = mode;
  std::string detail = "operator: gyro mode " + (mode ? std::string(nav::name(*mode)) : std::string("as the unit reports"));
  if (nav_) {
    const nav::GyroMode before = nav_->status().mode;
    nav_->set_operator_mode(mode);
    const auto after = nav_->status().mode;
    detail += before == after ? " (filter stays " + std::string(nav::name(after)) + ")"
                               : " (filter " + std::string(nav::name(before)) + " -> " + std::string(nav::name(after)) + ")";
    mode_ = after;  // said here: watch() does not say it again
  } else {
    detail += " (kept for the start)";
  }
  ModeState m = mode_state();
  if (!m.note.empty()) detail += "; " + m.note;
  if (now_) event(*now_, CoreEventKind::mode_change, detail);
  if (nav_) after_command();
  return m;
}

ModeState FilterCore::set_odometer_invalid(bool invalid) {
  odometer_invalid_ = invalid;
  if (nav_) nav_->set_odometer_valid(!invalid);
  std::string detail = std::string("operator: odometer-invalid mode ") + (invalid ? "on" : "off");
  if (!nav_) detail += " (kept for the start)";
  if (now_) event(*now_, CoreEventKind::odometer_invalid, detail);
  if (nav_) after_command();
  return mode_state();
}

ModeState FilterCore::dg_reset() {
  using Why = CommandRefused::Why;
  if (!nav_) throw CommandRefused(Why::conflict, "the filter has not started: no position yet");
  if (!nav_->reset_dg()) {
    throw CommandRefused(Why::conflict, "a DG reset needs directional mode; the filter is in " +
                                            std::string(nav::name(nav_->status().mode)) +
                                            " mode, where the gyrocompass's heading error is never folded");
  }
  dg_resets_ = nav_->status().dg_resets;  // said here: watch() does not say it again
  char detail[128];
  std::snprintf(detail, sizeof detail, "operator: DG reset %ld: heading adjustment now %.3f deg", dg_resets_,
                nav_->state().heading_adjustment_rad / deg);
  event(*now_, CoreEventKind::dg_reset, detail);
  after_command();
  return mode_state();
}

}  // namespace plans::daemon
