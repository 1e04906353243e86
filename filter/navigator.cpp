#include "filter/navigator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace plans::nav {
namespace {

double wrap_two_pi(double a) {
  const double w = std::fmod(a, 2.0 * geodesy::pi);
  return w < 0 ? w + 2.0 * geodesy::pi : w;
}

StateMatrix initial_covariance(const NavigatorConfig& c) {
  StateVector sd;
  sd << std::sqrt(c.process.map_height.variance), std::sqrt(c.process.baro_height.variance),
      std::sqrt(c.process.mag_heading.variance), c.initial_drift_sigma_rad_per_s,
      c.initial_heading_sigma_rad, c.initial_scale_sigma, c.initial_position_sigma_m,
      c.initial_position_sigma_m;
  return sd.cwiseAbs2().asDiagonal();
}

GyroMode filter_mode(GyroMode unit) {
  return unit == GyroMode::directional ? GyroMode::directional : GyroMode::gyrocompass;
}

}  // namespace

std::string_view name(Fusion f) {
  switch (f) {
    case Fusion::map_baro: return "map_baro";
    case Fusion::map_gnss_height: return "map_gnss_height";
    case Fusion::magnetic: return "magnetic";
    case Fusion::drift: return "drift";
    case Fusion::transit: return "transit";
    case Fusion::gnss_position: return "gnss_position";
    case Fusion::gnss_velocity: return "gnss_velocity";
    case Fusion::manual: return "manual";
  }
  return "?";
}

std::string_view name(Sensor s) {
  switch (s) {
    case Sensor::odometer: return "odometer";
    case Sensor::gyro: return "gyro";
    case Sensor::magnetic: return "magnetic";
    case Sensor::baro: return "baro";
    case Sensor::gnss: return "gnss";
  }
  return "?";
}

Navigator::Navigator(const NavigatorConfig& config, const geodesy::Position& start,
                     double start_time_s, const geomag::MagneticModel* model,
                     const terrain::ElevationMap* map)
    : config_(config),
      model_(model),
      map_(map),
      dr_(config.dr, start),
      ekf_(filter_mode(config.initial_mode), StateVector::Zero(), initial_covariance(config)),
      prefilter_(config.magnetic_prefilter_samples),
      now_s_(start_time_s),
      unit_mode_(config.initial_mode),
      height_msl_m_(start.height_m),
      last_map_baro_s_(start_time_s - config.map_baro_interval_s),
      last_dg_reset_s_(start_time_s) {
  status_.mode = ekf_.mode();
  status_.heading_initialised = config.heading_known_at_start;
  status_.gyro_settled = config.initial_mode != GyroMode::settling;
  update_mode();
  refresh_staleness();
  steps_ = StepRecorder(config.smoother_interval_s);
  steps_.start(now_s_, ekf_, epoch_solution());
}

EpochSolution Navigator::epoch_solution() const {
  const Solution s = solution();
  return {s.position.lat_rad, s.position.lon_rad, s.position.height_m, s.heading_rad, s.speed_mps, status_.mode};
}

void Navigator::close_step_if_due() {
  if (steps_.due(now_s_)) steps_.close(now_s_, ekf_, epoch_solution());
}

NavigatorState Navigator::state() const {
  NavigatorState s;
  s.time_s = now_s_;
  s.position = dr_.position();
  s.position.height_m = height_msl_m_;
  s.heading_adjustment_rad = dr_.heading_adjustment_rad();
  s.metres_per_pulse = dr_.metres_per_pulse();
  s.mode = ekf_.mode();
  s.x = ekf_.x();
  s.P = ekf_.P();
  s.height_msl_m = height_msl_m_;
  s.heading_initialised = status_.heading_initialised;
  return s;
}

Navigator Navigator::resume(const NavigatorConfig& config, const NavigatorState& state, double now_s,
                            const geomag::MagneticModel* model, const terrain::ElevationMap* map) {
  NavigatorConfig c = config;
  c.initial_mode = state.mode;
  c.heading_known_at_start = state.heading_initialised;
  Navigator n(c, state.position, state.time_s, model, map);
  DeadReckoningConfig dr = c.dr;
  dr.metres_per_pulse = state.metres_per_pulse;
  n.dr_ = DeadReckoner(dr, state.position, state.heading_adjustment_rad);
  n.ekf_ = ErrorStateEkf(filter_mode(state.mode), state.x, state.P);
  n.height_msl_m_ = state.height_msl_m;
  n.status_.mode = n.ekf_.mode();
  n.steps_ = StepRecorder(c.smoother_interval_s);  // a new run: its epoch 0 is the stored state
  n.steps_.start(state.time_s, n.ekf_, n.epoch_solution());
  if (now_s > state.time_s) n.predict_to(now_s, 0.0, n.dr_.dr_heading_rad(0.0));
  n.now_s_ = std::max(now_s, state.time_s);
  n.last_map_baro_s_ = n.now_s_ - c.map_baro_interval_s;
  n.last_dg_reset_s_ = n.now_s_;
  n.refresh_staleness();
  return n;
}

void Navigator::heard(Sensor s, double t_s) {
  status_.sensors[static_cast<std::size_t>(s)].last_s = t_s;
  refresh_staleness();
}

void Navigator::refresh_staleness() {
  for (std::size_t i = 0; i < status_.sensors.size(); ++i) {
    auto& st = status_.sensors[i];
    st.stale = !st.last_s || now_s_ - *st.last_s > config_.sensor_timeout_s[i];
  }
}

bool Navigator::heading_fusion_allowed() const {
  return gyro_valid_ && status_.gyro_settled;
}

void Navigator::monitor_settling(double t_s, double heading_rad) {
  if (unit_mode_ != GyroMode::settling) {
    settle_window_.clear();
    status_.gyro_settled = true;
    return;
  }
  if (status_.gyro_settled) return;  // settled stays settled until the unit leaves settling
  settle_window_.push_back({t_s, heading_rad});
  while (settle_window_.size() > 1 && t_s - settle_window_[1].t_s >= config_.settle_window_s) {
    settle_window_.erase(settle_window_.begin());
  }
  if (t_s - settle_window_.front().t_s < config_.settle_window_s) return;
  double lo = 0, hi = 0;
  for (const auto& h : settle_window_) {
    const double d = std::remainder(h.heading_rad - settle_window_.front().heading_rad, 2.0 * geodesy::pi);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  status_.gyro_settled = hi - lo <= config_.settle_spread_rad;
}

void Navigator::set_odometer_valid(bool valid) { status_.odometer_invalid = !valid; }

void Navigator::predict_to(double t_s, double distance_m, double heading_rad) {
  const double dt = t_s - now_s_;
  if (dt <= 0.0) return;
  close_step_if_due();
  now_s_ = t_s;
  // PHI's S·dt is the distance the DR solution moved over the prediction interval.
  steps_.transition(ekf_.predict(dt, {distance_m / dt, heading_rad}, process_model()), ekf_);
  travelled_north_m_ += distance_m * std::cos(heading_rad);
  travelled_east_m_ += distance_m * std::sin(heading_rad);
  history_.push_back({t_s, travelled_north_m_, travelled_east_m_, speed_mps_, heading_rad, aiding(),
                      supplied_estimate(), heading_folded_rad_});
  while (!history_.empty() && t_s - history_.front().t_s > config_.transit_max_age_s) history_.pop_front();
  if (status_.odometer_invalid) {
    ekf_.add_position_noise(config_.odometer_invalid_walk_m2_per_s * dt);
    steps_.transition(StateMatrix::Identity(), ekf_);
  }
  update_mode();
  if (ekf_.mode() == GyroMode::directional && t_s - last_dg_reset_s_ >= config_.dg_reset_interval_s) {
    dg_reset();
  }
  refresh_staleness();
}

void Navigator::update_speed(double t_s, double dt_s, double distance_m) {
  speed_window_.push_back({t_s, dt_s, distance_m});
  while (speed_window_.front().t_s <= t_s - config_.speed_window_s) speed_window_.pop_front();
  double distance = 0, span = 0;
  for (const auto& step : speed_window_) {
    distance += step.distance_m;
    span += step.dt_s;
  }
  speed_mps_ = span > 0 ? distance / span : 0.0;
}

SuppliedEstimate Navigator::supplied_estimate() const {
  return {ekf_.x()(kMapHeight), ekf_.x()(kGyroHeading), ekf_.x()(kSpeedFactor)};
}

void Navigator::on_time(double t_s) {
  speed_mps_ = 0.0;
  speed_window_.clear();
  stationary_since_s_.reset();
  predict_to(t_s, 0.0, dr_.dr_heading_rad(gyro_heading_rad_));
}

Navigator::Offset Navigator::offset_from_dr(double lat_rad, double lon_rad) const {
  const auto& p = dr_.position();
  const auto& ell = config_.dr.ellipsoid;
  return {(lat_rad - p.lat_rad) * (ell.meridional_radius_m(p.lat_rad) + p.height_m),
          geodesy::wrap_lon_rad(lon_rad - p.lon_rad) *
              ((ell.prime_vertical_radius_m(p.lat_rad) + p.height_m) * std::cos(p.lat_rad))};
}

ProcessModel Navigator::process_model() const {
  ProcessModel p = config_.process;
  // The gyrocompass error grows as 1/cos(lat) (report §3.1); capped where the fallback takes over.
  const double c = std::max(std::cos(dr_.position().lat_rad), 0.05);
  const double sigma5 = config_.gyrocompass_error_rad / c;
  p.gyro_heading.variance = sigma5 * sigma5;
  return p;
}

void Navigator::set_operator_mode(std::optional<GyroMode> mode) {
  if (mode) mode = filter_mode(*mode);
  operator_mode_ = mode;
  status_.operator_mode = mode;
  update_mode();
}

bool Navigator::reset_dg() {
  if (ekf_.mode() != GyroMode::directional) return false;
  close_step_if_due();
  dg_reset();
  return true;
}

void Navigator::set_heading(double heading_rad, double sigma_rad) {
  close_step_if_due();
  // The heading output is the DR heading + x̂5; x5 starts afresh, so the adjustment takes it all.
  dr_.correct_heading(std::remainder(heading_rad - dr_.dr_heading_rad(gyro_heading_rad_), 2.0 * geodesy::pi));
  ekf_.reinitialise(kGyroHeading, sigma_rad * sigma_rad);
  StateMatrix a = StateMatrix::Identity();
  a(kGyroHeading, kGyroHeading) = 0.0;  // nothing of the old x5 carries over
  steps_.transition(a, ekf_);
  status_.heading_initialised = true;
}

void Navigator::update_mode() {
  GyroMode want = operator_mode_ ? *operator_mode_ : filter_mode(unit_mode_);
  status_.dg_fallback = false;
  if (std::abs(dr_.position().lat_rad) > config_.dg_fallback_latitude_deg * geodesy::deg &&
      want == GyroMode::gyrocompass) {
    want = GyroMode::directional;
    status_.dg_fallback = true;
  }
  if (want != ekf_.mode()) {
    close_step_if_due();
    StateMatrix a = StateMatrix::Identity();
    if (ekf_.mode() == GyroMode::directional) a(kGyroDrift, kGyroDrift) = 0.0;  // x4 pinned at 0
    ekf_.set_mode(want, config_.initial_drift_sigma_rad_per_s * config_.initial_drift_sigma_rad_per_s);
    steps_.transition(a, ekf_);
    if (want == GyroMode::directional) last_dg_reset_s_ = now_s_;
  }
  status_.mode = unit_mode_ == GyroMode::settling && !status_.gyro_settled ? GyroMode::settling : ekf_.mode();
}

void Navigator::on_gyro(double t_s, double heading_rad, GyroMode unit_mode, bool fault) {
  if (config_.gyro_misalignment_rad != 0.0) heading_rad = wrap_two_pi(heading_rad + config_.gyro_misalignment_rad);
  gyro_valid_ = !fault && unit_mode != GyroMode::off;
  if (gyro_valid_) gyro_heading_rad_ = heading_rad;
  unit_mode_ = unit_mode;
  monitor_settling(t_s, heading_rad);
  update_mode();
  if (gyro_valid_) heard(Sensor::gyro, t_s);
}

void Navigator::set_magnetic_deviation(const std::optional<calibration::MagneticDeviation>& deviation) {
  config_.magnetic_deviation = deviation;
  prefilter_.reset();  // its batch so far was corrected with the old curve
}

void Navigator::set_gyro_misalignment(double misalignment_rad) {
  gyro_heading_rad_ = wrap_two_pi(gyro_heading_rad_ + misalignment_rad - config_.gyro_misalignment_rad);
  config_.gyro_misalignment_rad = misalignment_rad;
}

void Navigator::set_metres_per_pulse(double metres_per_pulse) {
  config_.dr.metres_per_pulse = metres_per_pulse;
  dr_.set_metres_per_pulse(metres_per_pulse);
}

DrStepResult Navigator::on_odometer(double t_s, const OdometerReading& reading,
                                    std::optional<double> pitch_rad) {
  if (!reading.fault) heard(Sensor::odometer, t_s);
  if (status_.odometer_invalid) {
    // The odometer says nothing about the motion: the position walks and fixes carry it.
    on_time(t_s);
    return {};
  }
  const DrStepResult r = dr_.on_odometer(reading, gyro_heading_rad_, pitch_rad);
  if (t_s <= now_s_) return r;
  const bool moved = r.outcome == DrOutcome::integrated;
  // The speed is distance over the odometer's own clock: arrival times jitter, the sensor's do not.
  update_speed(t_s, moved ? r.dt_s : t_s - now_s_, moved ? r.distance_m : 0.0);
  predict_to(t_s, moved ? r.distance_m : 0.0, r.heading_rad);

  // z4: stationary in DG mode, successive gyro headings measure the drift.
  const bool still = moved && r.distance_m == 0.0;
  if (ekf_.mode() == GyroMode::directional && still && gyro_valid_) {
    if (!stationary_since_s_) {
      stationary_since_s_ = t_s;
      stationary_gyro_rad_ = gyro_heading_rad_;
    } else if (t_s - *stationary_since_s_ >= config_.drift_interval_s) {
      apply(Fusion::drift, {stationary_drift(stationary_gyro_rad_, gyro_heading_rad_,
                                            t_s - *stationary_since_s_,
                                            config_.drift_rate_sigma_rad_per_s)});
      stationary_since_s_ = t_s;
      stationary_gyro_rad_ = gyro_heading_rad_;
    }
  } else {
    stationary_since_s_.reset();
  }
  return r;
}

void Navigator::on_magnetic_heading(double t_s, double magnetic_heading_rad) {
  heard(Sensor::magnetic, t_s);
  if (model_ == nullptr || !heading_fusion_allowed()) return;
  const auto& p = dr_.position();
  // The field changes over kilometres and years: it is evaluated again only when the vehicle has
  // moved field_refresh_m, the date has changed, or field_refresh_s has passed.
  if (!field_ || field_->year != config_.decimal_year || t_s - field_->t_s >= config_.field_refresh_s ||
      std::hypot((p.lat_rad - field_->at.lat_rad) * 6.4e6,
                 geodesy::wrap_lon_rad(p.lon_rad - field_->at.lon_rad) * 6.4e6 * std::cos(p.lat_rad)) >=
          config_.field_refresh_m) {
    try {
      field_ = FieldAt{t_s, p, config_.decimal_year,
                       model_->evaluate(p.lat_rad / geodesy::deg, p.lon_rad / geodesy::deg,
                                        height_msl_m_ / 1000.0, config_.decimal_year)};
    } catch (const geomag::OutOfRange&) {
      field_.reset();
      return;  // a date or place the model does not cover: no magnetic heading
    }
  }
  const geomag::MagneticElements& field = field_->field;
  status_.magnetic_deweighted = field.h_nt < config_.min_horizontal_field_nt;
  if (status_.magnetic_deweighted) {
    prefilter_.reset();
    return;
  }
  // Declination error grows as the field weakens: σ = variation / H (report §3.2), at most 90°; the
  // calibration's residual deviation adds to it.
  const double sigma3 = std::min(config_.field_variation_nt / field.h_nt, geodesy::pi / 2);
  config_.process.mag_heading.variance =
      sigma3 * sigma3 + config_.deviation_residual_rad * config_.deviation_residual_rad;
  const double declination_rad = field.declination_deg * geodesy::deg;
  const double true_magnetic =
      config_.magnetic_deviation ? config_.magnetic_deviation->corrected_heading_rad(magnetic_heading_rad, declination_rad)
                                 : magnetic_heading_rad + declination_rad;
  const auto mean = prefilter_.add(true_magnetic, dr_.dr_heading_rad(gyro_heading_rad_));
  if (!mean) return;
  const double r3 = magnetic_noise_variance(config_.magnetic_noise, field.h_nt, speed_mps_,
                                            prefilter_.samples());
  if (!status_.heading_initialised) {
    // A DG start without heading: the magnetic heading gives the heading adjustment, with the
    // magnetic error (its noise and the declination's Markov part) as its uncertainty.
    close_step_if_due();
    dr_.correct_heading(*mean);
    ekf_.reinitialise(kGyroHeading, r3 + config_.process.mag_heading.variance);
    StateMatrix a = StateMatrix::Identity();
    a(kGyroHeading, kGyroHeading) = 0.0;  // x5 starts afresh: nothing of the old one carries over
    steps_.transition(a, ekf_);
    status_.heading_initialised = true;
    return;
  }
  apply(Fusion::magnetic, {magnetic_minus_gyro(*mean, r3)});
}

void Navigator::on_baro(double t_s, double pressure_pa) {
  heard(Sensor::baro, t_s);
  double baro_m = 0;
  try {
    baro_m = config_.atmosphere.height_m(pressure_pa);
  } catch (const atmosphere::OutOfRange&) {
    return;
  }
  height_msl_m_ = baro_m + ekf_.x()(kBaroHeight);
  if (t_s - last_map_baro_s_ < config_.map_baro_interval_s || map_ == nullptr) return;
  last_map_baro_s_ = t_s;
  const auto& p = dr_.position();
  const auto map = map_height(p.lat_rad, p.lon_rad);
  status_.no_map = !map;
  if (!map) return;
  config_.process.map_height.variance = map->sigma_m * map->sigma_m;
  apply(Fusion::map_baro, {map_minus_baro(map->height_msl_m, baro_m, config_.map_baro_white_sigma_m)});
  height_msl_m_ = map->height_msl_m + ekf_.x()(kMapHeight);
}

std::optional<terrain::MapHeight> Navigator::map_height(double lat_rad, double lon_rad) const {
  auto h = map_->height(lat_rad / geodesy::deg, lon_rad / geodesy::deg);
  if (h && h->height_msl_m < config_.map_floor_msl_m) {
    h->height_msl_m = config_.map_floor_msl_m;
    const auto& e = map_->error_model();
    h->sigma_m = e.base_m + e.fraction * std::abs(config_.map_floor_msl_m);
  }
  return h;
}

void Navigator::on_gnss_position(double t_s, double lat_rad, double lon_rad,
                                 std::optional<double> height_msl_m, double hdop, double vdop) {
  on_gnss_position(t_s, lat_rad, lon_rad, height_msl_m,
                   GnssSigma{hdop * config_.gnss_sigma_per_hdop_m, hdop * config_.gnss_sigma_per_hdop_m,
                             vdop * config_.gnss_sigma_per_vdop_m});
}

void Navigator::on_gnss_position(double t_s, double lat_rad, double lon_rad,
                                 std::optional<double> height_msl_m, const GnssSigma& sigma) {
  heard(Sensor::gnss, t_s);
  const Offset d = offset_from_dr(lat_rad, lon_rad);
  const auto m = gnss_position(d.north_m, d.east_m, sigma.north_m, sigma.east_m);
  const Applied applied = apply(Fusion::gnss_position, {m.north, m.east});
  report_fix(Fusion::gnss_position, t_s, lat_rad, lon_rad, std::sqrt((m.north.r + m.east.r) / 2), &applied, {});
  if (height_msl_m && map_ != nullptr) {
    const auto map = map_height(lat_rad, lon_rad);
    if (map) {
      // z2's noise as a DOP-scaled one with unit DOP: the receiver's vertical σ itself.
      apply(Fusion::map_gnss_height, {map_minus_gnss_height(map->height_msl_m, *height_msl_m, 1.0,
                                                            sigma.up_m, config_.map_baro_white_sigma_m)});
    }
  }
}

void Navigator::on_manual_fix(double t_s, double lat_rad, double lon_rad, double sigma_m) {
  const Offset d = offset_from_dr(lat_rad, lon_rad);
  const auto m = gnss_position(d.north_m, d.east_m, sigma_m, sigma_m);
  const Applied applied = apply(Fusion::manual, {m.north, m.east});
  report_fix(Fusion::manual, t_s, lat_rad, lon_rad, sigma_m, &applied, {});
}

void Navigator::on_gnss_velocity(double t_s, double vn_mps, double ve_mps) {
  heard(Sensor::gnss, t_s);
  const double q = dr_.metres_per_pulse() / config_.speed_window_s;
  const double sigma = std::sqrt(config_.gnss_velocity_sigma_mps * config_.gnss_velocity_sigma_mps + q * q / 6.0);
  const auto m = gnss_velocity(vn_mps, ve_mps, speed_mps_, dr_.dr_heading_rad(gyro_heading_rad_), sigma);
  apply(Fusion::gnss_velocity, {m.north, m.east});
}

void Navigator::on_transit_fix(double t_s, double lat_rad, double lon_rad, double max_elevation_rad,
                               transit::Direction direction, transit::Side side,
                               std::optional<double> static_sigma_m) {
  FusionStatus& st = status_.fusion[static_cast<std::size_t>(Fusion::transit)];
  // What the filter knew and supplied at closest approach (now, if it is no older than the last step).
  Past then{now_s_, travelled_north_m_, travelled_east_m_, speed_mps_,
            dr_.dr_heading_rad(gyro_heading_rad_), aiding(), supplied_estimate(), heading_folded_rad_};
  if (t_s < now_s_) {
    const auto later = std::lower_bound(history_.begin(), history_.end(), t_s,
                                        [](const Past& p, double t) { return p.t_s < t; });
    if (history_.empty() || t_s < history_.front().t_s || later == history_.end()) {
      ++st.rejected;  // older than the history: the DR solution of that time is gone
      report_fix(Fusion::transit, t_s, lat_rad, lon_rad, std::numeric_limits<double>::quiet_NaN(), nullptr,
                 "closest approach older than the filter's history");
      return;
    }
    then = *later;
  }
  transit::TransitPass pass;
  pass.fix = {lat_rad, lon_rad, then.aiding.height_msl_m};
  pass.max_elevation_rad = max_elevation_rad;
  pass.direction = direction;
  pass.side = side;
  const auto geometry = transit::reconstruct_pass(pass, config_.transit_model);
  const auto sens = geometry.usable()
                        ? transit::sensitivity(geometry, {then.aiding.vn_mps, then.aiding.ve_mps, 0.0})
                        : transit::TransitSensitivity{};
  if (!geometry.usable() || !sens.ok()) {
    ++st.rejected;
    report_fix(Fusion::transit, t_s, lat_rad, lon_rad, std::numeric_limits<double>::quiet_NaN(), nullptr,
               "pass geometry unusable (elevation or direction)");
    return;
  }
  // The DR displacement since closest approach, excluding the filter's corrections.
  const double dn = travelled_north_m_ - then.north_m;
  const double de = travelled_east_m_ - then.east_m;
  // Fix − DR of that time = fix − (DR now − displacement).
  const Offset d = offset_from_dr(lat_rad, lon_rad);
  const double north = d.north_m + dn;
  const double east = d.east_m + de;
  // A DG reset since then moved x̂5 into the heading adjustment: x5 now = x5 then − what was folded.
  SuppliedEstimate supplied = then.estimate;
  supplied.x5_rad -= heading_folded_rad_ - then.heading_folded_rad;
  auto m = transit_fix(north, east, transit::filter_rows(sens), then.speed_mps, then.heading_rad,
                       static_sigma_m.value_or(config_.transit_static_sigma_m), supplied);
  // x7(then) = x7(now) − ∫(true − DR velocity): the heading and scale errors' work since then,
  // −(−Σ S dt sin θ)·x5 and −(Σ S dt cos θ)·x6 north; likewise east.
  m.north.h(kGyroHeading) += de;
  m.north.h(kSpeedFactor) -= dn;
  m.east.h(kGyroHeading) -= dn;
  m.east.h(kSpeedFactor) -= de;
  const Applied applied = apply(Fusion::transit, {m.north, m.east});
  report_fix(Fusion::transit, t_s, lat_rad, lon_rad, std::sqrt((m.north.r + m.east.r) / 2), &applied, {});
}

Navigator::Applied Navigator::apply(Fusion type, std::initializer_list<ScalarMeasurement> set) {
  const auto i = static_cast<std::size_t>(type);
  FusionStatus& st = status_.fusion[i];
  Applied applied;
  std::size_t k = 0;
  for (const auto& m : set) {
    const auto out = ekf_.update(m.z, m.h, m.r, config_.gate_sigma[i]);
    st.last_innovation = out.innovation;
    st.last_test_ratio = out.test_ratio;
    out.accepted ? ++st.accepted : ++st.rejected;
    if (out.accepted) steps_.updated();
    applied.any = applied.any || out.accepted;
    if (k < applied.outcome.size()) applied.outcome[k++] = out;
  }
  // Fold the estimates into the DR solution only after the whole set: every z of the set was formed
  // against the DR solution as it was before it.
  if (applied.any) feed_back();
  return applied;
}

void Navigator::report_fix(Fusion type, double t_s, double lat_rad, double lon_rad, double sigma_m,
                           const Applied* applied, std::string reason) {
  FixReport r;
  r.sequence = last_fix_ ? last_fix_->sequence + 1 : 1;
  r.type = type, r.t_s = t_s, r.lat_rad = lat_rad, r.lon_rad = lon_rad, r.sigma_m = sigma_m;
  r.innovation_north_m = r.innovation_east_m = std::numeric_limits<double>::quiet_NaN();
  if (applied) {
    r.innovation_north_m = applied->outcome[0].innovation;
    r.innovation_east_m = applied->outcome[1].innovation;
    r.test_ratio = std::max(applied->outcome[0].test_ratio, applied->outcome[1].test_ratio);
    r.accepted = applied->any;
    if (!r.accepted) {
      char why[96];
      std::snprintf(why, sizeof why, "outside the %.0f-sigma gate (test ratio %.2f)",
                    config_.gate_sigma[static_cast<std::size_t>(type)], r.test_ratio);
      reason = why;
    } else if (!applied->outcome[0].accepted || !applied->outcome[1].accepted) {
      reason = applied->outcome[0].accepted ? "east component outside the gate" : "north component outside the gate";
    }
  }
  r.reason = std::move(reason);
  last_fix_ = std::move(r);
}

void Navigator::feed_back() {
  const double north = ekf_.take(kNorth);
  steps_.folded(kNorth, north, ekf_);
  const double east = ekf_.take(kEast);
  steps_.folded(kEast, east, ekf_);
  dr_.correct_position(north, east);
  const double scale = ekf_.take(kSpeedFactor);
  steps_.folded(kSpeedFactor, scale, ekf_);
  dr_.correct_scale(scale);
}

void Navigator::dg_reset() {
  const double folded = ekf_.take(kGyroHeading);
  steps_.folded(kGyroHeading, folded, ekf_);
  dr_.correct_heading(folded);
  heading_folded_rad_ += folded;
  last_dg_reset_s_ = now_s_;
  ++status_.dg_resets;
}

Navigator::Aiding Navigator::aiding() const {
  const Solution s = solution();
  return {s.vn_mps, s.ve_mps, height_msl_m_};
}

Solution Navigator::solution() const {
  Solution s;
  s.time_s = now_s_;
  const auto& x = ekf_.x();
  // Between updates the position states hold what PHI carried over from an unfolded x5 (GC mode).
  s.position = geodesy::dr_step(config_.dr.ellipsoid, dr_.position(), x(kNorth), x(kEast), 1.0);
  s.position.height_m = height_msl_m_;
  const auto& p = ekf_.P();
  s.heading_rad = wrap_two_pi(dr_.dr_heading_rad(gyro_heading_rad_) + x(kGyroHeading));
  s.speed_mps = speed_mps_ * (1.0 + x(kSpeedFactor));
  s.vn_mps = s.speed_mps * std::cos(s.heading_rad);
  s.ve_mps = s.speed_mps * std::sin(s.heading_rad);
  s.sigma_north_m = std::sqrt(p(kNorth, kNorth));
  s.sigma_east_m = std::sqrt(p(kEast, kEast));
  s.sigma_height_m = std::sqrt(p(kMapHeight, kMapHeight));
  s.sigma_heading_rad = std::sqrt(p(kGyroHeading, kGyroHeading));
  return s;
}

}  // namespace plans::nav
