#include "filter/late_fix.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "filter/overloaded.hpp"

namespace plans::nav {

namespace {
// The replay stops at the last input before the TCA: the inner navigator's own history needs to
// reach back only across that one gap.
constexpr double kInnerHistory_s = 5.0;

NavigatorConfig inner(NavigatorConfig c) {
  c.transit_max_age_s = std::min(c.transit_max_age_s, kInnerHistory_s);
  return c;
}
}  // namespace

LateFixNavigator::LateFixNavigator(const NavigatorConfig& config, const geodesy::Position& start,
                                   double start_time_s, const geomag::MagneticModel* model,
                                   const terrain::ElevationMap* map, const LateFixConfig& late)
    : nav_(inner(config), start, start_time_s, model, map), late_(late),
      max_delay_s_(config.transit_max_age_s), last_t_s_(start_time_s) {
  collect(nav_);
  checkpoints_.push_back({start_time_s, nav_});
}

void LateFixNavigator::collect(Navigator& nav) {
  auto s = nav.take_steps();
  steps_.insert(steps_.end(), std::make_move_iterator(s.begin()), std::make_move_iterator(s.end()));
}

void LateFixNavigator::close_step() {
  nav_.close_step();
  collect(nav_);
}

LateFixNavigator LateFixNavigator::resume(const NavigatorConfig& config, const NavigatorState& state,
                                          double now_s, const geomag::MagneticModel* model,
                                          const terrain::ElevationMap* map, const LateFixConfig& late) {
  LateFixNavigator n(config, state.position, now_s, model, map, late);
  n.nav_ = Navigator::resume(inner(config), state, now_s, model, map);
  n.steps_.clear();  // the resumed run's record replaces the fresh navigator's start
  n.collect(n.nav_);
  n.last_t_s_ = std::max(now_s, state.time_s);
  n.checkpoints_.clear();
  n.checkpoints_.push_back({n.last_t_s_, n.nav_});
  return n;
}

void LateFixNavigator::apply(Navigator& nav, const Input& in) {
  const double t = in.t_s;
  std::visit(Overloaded{
                 [&](const Gyro& g) { nav.on_gyro(t, g.heading_rad, g.mode, g.fault); },
                 [&](const Odometer& o) { nav.on_odometer(t, o.reading, o.pitch_rad); },
                 [&](const Magnetic& m) { nav.on_magnetic_heading(t, m.heading_rad); },
                 [&](const Baro& b) { nav.on_baro(t, b.pressure_pa); },
                 [&](const GnssDop& g) { nav.on_gnss_position(t, g.lat_rad, g.lon_rad, g.height_msl_m, g.hdop, g.vdop); },
                 [&](const GnssSig& g) { nav.on_gnss_position(t, g.lat_rad, g.lon_rad, g.height_msl_m, g.sigma); },
                 [&](const GnssVel& g) { nav.on_gnss_velocity(t, g.vn_mps, g.ve_mps); },
                 [&](const Transit& f) {
                   nav.on_transit_fix(t, f.lat_rad, f.lon_rad, f.max_elevation_rad, f.direction, f.side,
                                      f.static_sigma_m);
                 },
                 [&](const Manual& f) { nav.on_manual_fix(t, f.lat_rad, f.lon_rad, f.sigma_m); },
                 [&](const Time&) { nav.on_time(t); },
                 [&](const OdometerValid& v) { nav.set_odometer_valid(v.valid); },
                 [&](const DecimalYear& y) { nav.set_decimal_year(y.year); },
                 [&](const OperatorMode& m) { nav.set_operator_mode(m.mode); },
                 [&](const DgReset&) { nav.reset_dg(); },
                 [&](const Heading& h) { nav.set_heading(h.heading_rad, h.sigma_rad); },
                 [&](const MagneticDeviation& d) { nav.set_magnetic_deviation(d.deviation); },
                 [&](const GyroMisalignment& g) { nav.set_gyro_misalignment(g.rad); },
                 [&](const MetresPerPulse& m) { nav.set_metres_per_pulse(m.metres); },
             },
             in.kind);
}

void LateFixNavigator::checkpoint_if_due(double t_s) {
  // A checkpoint holds every input up to last_t_s_: take it only once time moves past it.
  if (t_s > last_t_s_ && last_t_s_ - checkpoints_.back().t_s >= late_.checkpoint_interval_s) {
    checkpoints_.push_back({last_t_s_, nav_});
    prune();
  }
}

void LateFixNavigator::prune() {
  // Keep the newest checkpoint older than the longest delay, and the inputs after it.
  const double horizon = last_t_s_ - max_delay_s_;
  while (checkpoints_.size() > 1 && checkpoints_[1].t_s <= horizon) checkpoints_.pop_front();
  const double keep_after = checkpoints_.front().t_s;
  while (!log_.empty() && log_.front().t_s <= keep_after) log_.pop_front();
}

void LateFixNavigator::take(double t_s, Kind kind) {
  checkpoint_if_due(t_s);
  log_.push_back({t_s, std::move(kind)});
  apply(nav_, log_.back());
  collect(nav_);
  last_t_s_ = std::max(last_t_s_, t_s);
}

void LateFixNavigator::on_gyro(double t_s, double heading_rad, GyroMode unit_mode, bool fault) {
  take(t_s, Gyro{heading_rad, unit_mode, fault});
}
DrStepResult LateFixNavigator::on_odometer(double t_s, const OdometerReading& reading,
                                           std::optional<double> pitch_rad) {
  checkpoint_if_due(t_s);
  log_.push_back({t_s, Odometer{reading, pitch_rad}});
  last_t_s_ = std::max(last_t_s_, t_s);
  const DrStepResult r = nav_.on_odometer(t_s, reading, pitch_rad);
  collect(nav_);
  return r;
}
void LateFixNavigator::on_magnetic_heading(double t_s, double magnetic_heading_rad) {
  take(t_s, Magnetic{magnetic_heading_rad});
}
void LateFixNavigator::on_baro(double t_s, double pressure_pa) { take(t_s, Baro{pressure_pa}); }
void LateFixNavigator::on_gnss_position(double t_s, double lat_rad, double lon_rad,
                                        std::optional<double> height_msl_m, double hdop, double vdop) {
  take(t_s, GnssDop{lat_rad, lon_rad, height_msl_m, hdop, vdop});
  record_fix(nav_.last_fix());
}
void LateFixNavigator::on_gnss_position(double t_s, double lat_rad, double lon_rad,
                                        std::optional<double> height_msl_m, const Navigator::GnssSigma& sigma) {
  take(t_s, GnssSig{lat_rad, lon_rad, height_msl_m, sigma});
  record_fix(nav_.last_fix());
}

void LateFixNavigator::record_fix(const std::optional<FixReport>& report) {
  if (!report) return;
  const long sequence = last_fix_ ? last_fix_->sequence + 1 : 1;
  last_fix_ = report;
  last_fix_->sequence = sequence;
}
void LateFixNavigator::on_gnss_velocity(double t_s, double vn_mps, double ve_mps) {
  take(t_s, GnssVel{vn_mps, ve_mps});
}
void LateFixNavigator::on_time(double t_s) { take(t_s, Time{}); }
void LateFixNavigator::set_odometer_valid(bool valid) { take(last_t_s_, OdometerValid{valid}); }
void LateFixNavigator::set_decimal_year(double year) { take(last_t_s_, DecimalYear{year}); }
void LateFixNavigator::set_operator_mode(std::optional<GyroMode> mode) { take(last_t_s_, OperatorMode{mode}); }
void LateFixNavigator::set_heading(double heading_rad, double sigma_rad) {
  take(last_t_s_, Heading{heading_rad, sigma_rad});
}
bool LateFixNavigator::reset_dg() {
  if (nav_.ekf().mode() != GyroMode::directional) return false;
  take(last_t_s_, DgReset{});
  return true;
}

double LateFixNavigator::earliest_fix_s() const {
  return std::max(last_t_s_ - max_delay_s_, checkpoints_.front().t_s);
}

bool LateFixNavigator::on_manual_fix(double t_s, double lat_rad, double lon_rad, double sigma_m) {
  if (t_s <= earliest_fix_s()) return false;
  // The navigator compares a manual fix with its DR solution now: at once only if nothing later is
  // logged, else by replay from before it.
  if (t_s >= last_t_s_) {
    take(t_s, Manual{lat_rad, lon_rad, sigma_m});
    record_fix(nav_.last_fix());
  } else {
    fuse_at(t_s, Manual{lat_rad, lon_rad, sigma_m}, false);
  }
  return true;
}

void LateFixNavigator::set_magnetic_deviation(const std::optional<calibration::MagneticDeviation>& deviation) {
  take(last_t_s_, MagneticDeviation{deviation});
}
void LateFixNavigator::set_gyro_misalignment(double misalignment_rad) {
  take(last_t_s_, GyroMisalignment{misalignment_rad});
}
void LateFixNavigator::set_metres_per_pulse(double metres_per_pulse) {
  take(last_t_s_, MetresPerPulse{metres_per_pulse});
}

void LateFixNavigator::on_transit_fix(double t_s, double lat_rad, double lon_rad, double max_elevation_rad,
                                      transit::Direction direction, transit::Side side,
                                      std::optional<double> static_sigma_m) {
  const Transit fix{lat_rad, lon_rad, max_elevation_rad, direction, side, static_sigma_m};
  // Within the navigator's own history: fused now.
  const bool recent = t_s >= last_t_s_ - kInnerHistory_s / 2;
  const bool too_old = last_t_s_ - t_s > max_delay_s_ || t_s <= checkpoints_.front().t_s;
  if (too_old) {  // the navigator refuses and counts it; nothing to replay
    nav_.on_transit_fix(t_s, lat_rad, lon_rad, max_elevation_rad, direction, side, static_sigma_m);
    collect(nav_);
    record_fix(nav_.last_fix());
    return;
  }
  fuse_at(t_s, fix, recent);
}

void LateFixNavigator::fuse_at(double t_s, Kind fix, bool now) {
  auto at = std::upper_bound(log_.begin(), log_.end(), t_s,
                             [](double t, const Input& in) { return t < in.t_s; });
  if (now) {
    apply(nav_, *log_.insert(at, Input{t_s, std::move(fix)}));
    collect(nav_);
    record_fix(nav_.last_fix());
    return;
  }
  // Back to the newest checkpoint before the TCA, then forward through the log with the fix
  // inserted after the last input at or before the TCA; checkpoints after the TCA are retaken.
  auto cp = std::lower_bound(checkpoints_.begin(), checkpoints_.end(), t_s,
                             [](const Checkpoint& c, double t) { return c.t_s < t; });
  --cp;  // exists: the front checkpoint is older than the TCA
  Navigator nav = cp->nav;
  const double from = cp->t_s;
  checkpoints_.erase(std::next(cp), checkpoints_.end());
  const auto inserted = log_.insert(at, Input{t_s, std::move(fix)});
  double last = from;
  for (auto it = std::upper_bound(log_.begin(), log_.end(), from,
                                  [](double t, const Input& in) { return t < in.t_s; });
       it != log_.end(); ++it) {
    if (it->t_s > last && last - checkpoints_.back().t_s >= late_.checkpoint_interval_s) {
      checkpoints_.push_back({last, nav});
    }
    apply(nav, *it);
    collect(nav);
    if (it == inserted) record_fix(nav.last_fix());
    last = std::max(last, it->t_s);
  }
  nav_ = std::move(nav);
  ++replays_;
}

}  // namespace plans::nav
