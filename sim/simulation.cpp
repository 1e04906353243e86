#include "sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <optional>

#include "filter/atmosphere.hpp"
#include "filter/geodesy.hpp"
#include "filter/late_fix.hpp"
#include "geodata/geodata.hpp"
#include "sim/random.hpp"
#include "sim/transit_sky.hpp"

namespace plans::sim {

using geodesy::deg;
using geodesy::pi;

namespace {

constexpr double kDt = 0.25;           // odometer and gyro rate, 4 Hz
constexpr int kStepsPerSecond = 4;
constexpr double kBaroInterval = 10.0;  // s
constexpr double kCelsius = 15.0;       // the baro's temperature channel: not used by the filter

double wrap_pi(double a) { return std::remainder(a, 2 * pi); }
double wrap_two_pi(double a) {
  const double w = std::fmod(a, 2 * pi);
  return w < 0 ? w + 2 * pi : w;
}

// a − b in metres north and east at b.
struct Offset {
  double north_m, east_m;
};
// The smoother's record with an epoch at every sample time (and where updates need one).
nav::NavigatorConfig smoothed_at(nav::NavigatorConfig c, double sample_interval_s) {
  c.smoother_interval_s = sample_interval_s;
  return c;
}

Offset offset(const geodesy::Ellipsoid& e, const geodesy::Position& a, const geodesy::Position& b) {
  return {(a.lat_rad - b.lat_rad) * e.meridional_radius_m(b.lat_rad),
          geodesy::wrap_lon_rad(a.lon_rad - b.lon_rad) * e.prime_vertical_radius_m(b.lat_rad) *
              std::cos(b.lat_rad)};
}
double distance(const geodesy::Ellipsoid& e, const geodesy::Position& a, const geodesy::Position& b) {
  const auto d = offset(e, a, b);
  return std::hypot(d.north_m, d.east_m);
}

// The truth's terrain: the map (sea floor read as the surface, as the navigator does) plus the map's
// error, a Gauss–Markov process in distance travelled with the map's own 1σ.
struct Terrain {
  const terrain::ElevationMap* map;
  double floor_m, correlation_m;
  double error_m = 0;
  struct Read {
    double height_m, sigma_m;
  };
  Read read(const geodesy::Position& p) const {
    const auto h = map->height(p.lat_rad / deg, p.lon_rad / deg);
    if (!h) return {0.0, map->error_model().base_m};
    if (h->height_msl_m < floor_m) {
      return {floor_m, map->error_model().base_m + map->error_model().fraction * std::abs(floor_m)};
    }
    return {h->height_msl_m, h->sigma_m};
  }
  void start(const geodesy::Position& p, Gaussian& n01) { error_m = read(p).sigma_m * n01(); }
  double true_height(const geodesy::Position& p, double moved_m, Gaussian& n01) {
    const Read r = read(p);
    GaussMarkov g{correlation_m, error_m};
    error_m = g.step(moved_m, r.sigma_m * r.sigma_m, n01);  // "time" is distance here
    return r.height_m + error_m;
  }
};

class Run {
 public:
  Run(const Scenario& s, const SensorModel& m, const Environment& env, const RunOptions& o)
      : s_(s), m_(m), env_(env), o_(o), config_(smoothed_at(filter_config(s, m), o.sample_interval_s)), e_(config_.dr.ellipsoid),
        n01_(o.seed),
        truth_{s.lat_deg * deg, s.lon_deg * deg, 0.0},
        heading_(s.heading_deg * deg),
        terrain_{&env.map, config_.map_floor_msl_m, m.height.map_correlation_m},
        constellation_(Constellation::random(m.fixes.satellites, config_.transit_model, n01_)),
        detector_(constellation_),
        nav_(config_, truth_, 0.0, &env.model, &env.map) {
    terrain_.start(truth_, n01_);
    truth_.height_m = terrain_.true_height(truth_, 0.0, n01_);
    // Errors at t = 0, drawn from the same statistics the filter assumes for them.
    const auto& g = m.gyro;
    misalignment_rad_ = g.misalignment_sigma_deg * deg * n01_();
    gc_.tau_s = g.gc_tau_s;
    gc_.x = gc_sigma(truth_.lat_rad) * n01_();
    drift_.tau_s = g.dg_drift_tau_s;
    drift_.x = g.dg_drift_sigma_deg_per_h * deg / 3600.0 * n01_();
    dg_heading_rad_ = config_.initial_heading_sigma_rad * n01_();
    odo_bias_ = m.odometer.bias_sigma * n01_();
    odo_markov_.tau_s = m.odometer.markov_tau_s;
    odo_markov_.x = m.odometer.markov_sigma * n01_();
    variation_.tau_s = m.flux.variation_tau_s;
    variation_.x = field_sigma_rad(truth_) * n01_();
    hard_phase_ = 2 * pi * n01_.uniform();
    soft_phase_ = 2 * pi * n01_.uniform();
    flux_misalignment_rad_ = m.flux.misalignment_deg * deg * n01_();
    if (s.calibration) {
      // A calibration session: the constant errors are the scenario's, not drawn (the draws above
      // still happen, so the other processes get the numbers they always had).
      const auto& c = *s.calibration;
      misalignment_rad_ = c.gyro_misalignment_deg * deg;
      odo_bias_ = c.odometer_scale_error;
      hard_phase_ = c.hard_iron_phase_deg * deg;
      soft_phase_ = c.soft_iron_phase_deg * deg;
      flux_misalignment_rad_ = c.flux_misalignment_deg * deg;
    }
    weather_.tau_s = m.height.weather_tau_s;
    weather_.x = m.height.weather_sigma_pa * n01_();
    // The navigator starts from a position with the filter's initial error.
    const double s0 = config_.initial_position_sigma_m;
    start_estimate_ = geodesy::dr_step(e_, truth_, s0 * n01_(), s0 * n01_(), 1.0);
    start_estimate_.height_m = truth_.height_m;
    nav_ = nav::LateFixNavigator(config_, start_estimate_, 0.0, &env.model, &env.map);
    dr_ = start_estimate_;
  }

  RunResult run() {
    const long steps = std::lround(o_.hours * 3600.0 / kDt);
    const long sample_every = std::lround(o_.sample_interval_s / kDt);
    const long detect_every = std::lround(detector_.step_s() / kDt);
    for (long i = 1; i <= steps; ++i) {
      t_ = static_cast<double>(i) * kDt;
      move_truth();
      odometer_and_gyro();
      if (i % kStepsPerSecond == 0) {
        fluxvalve();
        remember();
        if (o_.sink) o_.sink->truth(t_, truth_, heading_, speed_);
      }
      if (i % std::lround(kBaroInterval / kDt) == 0) baro();
      gnss();
      if (i % detect_every == 0) {
        for (const auto& p : detector_.update(t_, truth_)) pass(p);
      }
      report_due_fixes();
      advance_fix_track();
      if (i % sample_every == 0) {
        result_.samples.push_back(sample());
        sampled_truth_.push_back({truth_, heading_});
      }
    }
    smooth_samples();
    result_.fixes_accepted = static_cast<int>(nav_.status().fusion[static_cast<int>(nav::Fusion::transit)].accepted);
    result_.status = nav_.status();
    return std::move(result_);
  }

 private:
  double gc_sigma(double lat_rad) const {
    return m_.gyro.gc_sigma_equator_deg * deg / std::max(std::cos(lat_rad), 0.05);
  }
  geomag::MagneticElements field_at(const geodesy::Position& p) const {
    return env_.model.evaluate(p.lat_rad / deg, p.lon_rad / deg, p.height_m / 1000.0, s_.decimal_year);
  }
  double field_sigma_rad(const geodesy::Position& p) const {
    return std::min(m_.flux.field_variation_nt / field_at(p).h_nt, pi / 2);
  }

  void move_truth() {
    const double v0 = speed_at(s_, t_ - kDt), v1 = speed_at(s_, t_);
    speed_ = v1;
    for (const auto& turn : s_.turns) {
      if (t_ >= turn.at_s) target_heading_ = turn.heading_deg * deg;
    }
    if (target_heading_) {
      const double diff = wrap_pi(*target_heading_ - heading_);
      const double max_turn = s_.turn_rate_deg_per_s * deg * kDt;
      heading_ = wrap_two_pi(heading_ + std::clamp(diff, -max_turn, max_turn));
    }
    const double ds = 0.5 * (v0 + v1) * kDt;
    step_distance_m_ = ds;
    const double h = truth_.height_m;
    truth_ = geodesy::dr_step(e_, truth_, ds / kDt * std::cos(heading_), ds / kDt * std::sin(heading_), kDt);
    truth_.height_m = h;
    if (ds > 0) truth_.height_m = terrain_.true_height(truth_, ds, n01_);
  }

  void odometer_and_gyro() {
    const auto& om = m_.odometer;
    odo_markov_.step(kDt, om.markov_sigma * om.markov_sigma, n01_);
    const double e = odo_bias_ + odo_markov_.x + om.slip_white_sigma * n01_();
    const double odo_m = step_distance_m_ * (1.0 + e);
    pulse_carry_ += odo_m / s_.metres_per_pulse;
    const double whole = std::floor(pulse_carry_);
    pulse_carry_ -= whole;
    pulses_ += static_cast<std::uint32_t>(whole);
    sensor_ms_ = static_cast<std::uint16_t>(sensor_ms_ + 250);
    // Pure dead reckoning: the nominal scale and the raw gyro.
    const double dr_dist = whole * s_.metres_per_pulse;
    dr_ = geodesy::dr_step(e_, dr_, dr_dist / kDt * std::cos(gyro_out_), dr_dist / kDt * std::sin(gyro_out_), kDt);

    // Gyro: x5 = true − gyro heading.
    if (s_.mode == nav::GyroMode::directional) {
      const double t4 = drift_.tau_s;
      dg_heading_rad_ += t4 * (1.0 - std::exp(-kDt / t4)) * drift_.x;
      const double sd = m_.gyro.dg_drift_sigma_deg_per_h * deg / 3600.0;
      drift_.step(kDt, sd * sd, n01_);
      x5_ = dg_heading_rad_ + misalignment_rad_;
    } else {
      const double s5 = gc_sigma(truth_.lat_rad);
      x5_ = gc_.step(kDt, s5 * s5, n01_) + misalignment_rad_;
    }
    const double res = m_.gyro.resolution_deg * deg;
    gyro_out_ = wrap_two_pi(std::round(wrap_two_pi(heading_ - x5_) / res) * res);
    const nav::OdometerReading reading{pulses_, sensor_ms_, false, false};
    if (o_.sink) {
      o_.sink->gyro(t_, gyro_out_, s_.mode, true);
      o_.sink->odometer(t_, reading);
    }
    nav_.on_gyro(t_, gyro_out_, s_.mode);
    nav_.on_odometer(t_, reading);
  }

  void fluxvalve() {
    // The true field, evaluated every 200 m or 20 s (it changes over kilometres).
    if (t_ - field_t_ >= 20.0 || distance(e_, truth_, field_pos_) >= 200.0) {
      field_ = field_at(truth_);
      field_t_ = t_, field_pos_ = truth_;
    }
    const auto& field = field_;
    const double h = std::max(field.h_nt, 1.0);
    const auto& f = m_.flux;
    const double s3 = std::min(f.field_variation_nt / h, pi / 2);
    variation_.step(1.0, s3 * s3, n01_);
    const double magnetic_true = heading_ - field.declination_deg * deg;  // θm
    const double fr = f.static_field_noise_nt;
    const double white = std::hypot(fr / (h + fr / pi), f.gimbal_nt_s_per_m * speed_ / h);
    const double out = magnetic_true - variation_.x + f.hard_iron_deg * deg * std::sin(magnetic_true + hard_phase_) +
                       f.soft_iron_deg * deg * std::sin(2 * magnetic_true + soft_phase_) +
                       flux_misalignment_rad_ + white * n01_();
    flux_out_ = wrap_two_pi(out);
    flux_error_rad_ = wrap_pi(heading_ - (flux_out_ + field.declination_deg * deg));
    if (o_.sink) o_.sink->fluxvalve(t_, flux_out_);
    nav_.on_magnetic_heading(t_, flux_out_);
  }

  void baro() {
    const auto& hm = m_.height;
    weather_.step(kBaroInterval, hm.weather_sigma_pa * hm.weather_sigma_pa, n01_);
    const double reading_height = truth_.height_m + hm.transducer_sigma_m * n01_();
    const double p = config_.atmosphere.pressure_pa(std::clamp(reading_height, atmosphere::min_height_m,
                                                               atmosphere::max_height_m)) *
                     (1.0 + weather_.x / config_.atmosphere.p0_pa);
    if (o_.sink) o_.sink->baro(t_, p, kCelsius);
    nav_.on_baro(t_, p);
  }

  bool gnss_available() const {
    if (!s_.gnss) return false;
    const auto& g = *s_.gnss;
    if (t_ < g.start_s) return false;
    return std::fmod(t_ - g.start_s, g.period_s) < g.available_s;
  }
  void gnss() {
    if (!s_.gnss || !gnss_available()) return;
    if (t_ - last_gnss_s_ < s_.gnss->interval_s - 1e-9) return;
    last_gnss_s_ = t_;
    const auto& fm = m_.fixes;
    GnssReading r;
    r.hdop = fm.gnss_min_hdop + (fm.gnss_max_hdop - fm.gnss_min_hdop) * n01_.uniform();
    r.vdop = 1.5 * r.hdop;
    r.sigma_north_m = r.sigma_east_m = r.hdop * fm.gnss_sigma_per_hdop_m;
    r.sigma_up_m = r.vdop * config_.gnss_sigma_per_vdop_m;
    const auto at = geodesy::dr_step(e_, truth_, r.sigma_north_m * n01_(), r.sigma_east_m * n01_(), 1.0);
    r.lat_rad = at.lat_rad, r.lon_rad = at.lon_rad;
    r.height_msl_m = truth_.height_m + r.sigma_up_m * n01_();
    r.vn_mps = speed_ * std::cos(heading_) + fm.gnss_velocity_sigma_mps * n01_();
    r.ve_mps = speed_ * std::sin(heading_) + fm.gnss_velocity_sigma_mps * n01_();
    if (o_.sink) o_.sink->gnss(t_, r);
    nav_.on_gnss_position(t_, r.lat_rad, r.lon_rad, r.height_msl_m, r.hdop, r.vdop);
    nav_.on_gnss_velocity(t_, r.vn_mps, r.ve_mps);
  }

  // Once a second: what the truth was and what the filter supplied to the receiver.
  struct Moment {
    double t_s;
    geodesy::Position truth;
    double vn_mps, ve_mps;
    nav::Navigator::Aiding aiding;
    geodesy::Position solution;
  };
  void remember() {
    history_.push_back({t_, truth_, speed_ * std::cos(heading_), speed_ * std::sin(heading_), nav_.aiding(),
                        nav_.solution().position});
    while (history_.size() > 3600) history_.pop_front();
  }
  const Moment& moment_at(double t_s) const {
    const auto it = std::lower_bound(history_.begin(), history_.end(), t_s,
                                     [](const Moment& m, double t) { return m.t_s < t; });
    if (it == history_.end()) return history_.back();
    if (it != history_.begin() && t_s - std::prev(it)->t_s < it->t_s - t_s) return *std::prev(it);
    return *it;
  }

  struct Pending {
    DetectedPass pass;
    Moment at;
    double report_s;
  };
  void pass(const DetectedPass& p) {
    ++result_.passes;
    if (!s_.transit) return;
    if (!p.tracked) {
      ++result_.passes_untracked;
      return;
    }
    pending_.push_back({p, moment_at(p.tca_s), p.tca_s + m_.fixes.transit_report_delay_s});
  }
  void report_due_fixes() {
    while (!pending_.empty() && pending_.front().report_s <= t_) {
      const Pending q = pending_.front();
      pending_.pop_front();
      fix(q);
    }
  }
  void fix(const Pending& q) {
    transit::TransitPass tp{q.at.truth, q.pass.max_elevation_rad, q.pass.direction, q.pass.side};
    const auto geometry = transit::reconstruct_pass(tp, config_.transit_model);
    if (!geometry.usable()) return;  // too low, too high, too short: the receiver gives no fix
    transit::ReceiverTrack track;
    track.height_m = q.at.truth.height_m;
    track.vn_mps = q.at.vn_mps, track.ve_mps = q.at.ve_mps;
    const auto counts = transit::simulate_counts(geometry, track, 0.0);
    const auto solved = transit::solve_fix(geometry, counts, q.at.aiding.height_msl_m, q.at.aiding.vn_mps,
                                           q.at.aiding.ve_mps);
    if (!solved.converged()) return;
    const double st = m_.fixes.transit_static_sigma_m;
    const auto at = geodesy::dr_step(e_, q.at.truth, solved.north_m + st * n01_(), solved.east_m + st * n01_(), 1.0);
    TransitReport r{q.pass.tca_s, at.lat_rad, at.lon_rad, q.pass.max_elevation_rad, q.pass.direction,
                    q.pass.side, st};
    ++result_.fixes_reported;
    result_.fix_times_s.push_back(r.tca_s);
    if (o_.sink) o_.sink->transit(t_, r);
    // "Transit position": the fix, carried to now by the filter's own motion since its closest approach,
    // measured on the filter's track before it fuses the fix (after, the track jumps by the filter's
    // correction, which is not motion: counting it made the figure 327 m instead of 220 m at 65°N).
    const auto now = nav_.solution().position;
    const auto moved = offset(e_, now, q.at.solution);
    fix_track_ = geodesy::dr_step(e_, at, moved.north_m, moved.east_m, 1.0);
    nav_.on_transit_fix(r.tca_s, r.lat_rad, r.lon_rad, r.max_elevation_rad, r.direction, r.side, r.sigma_m);
  }
  void advance_fix_track() {
    if (!fix_track_) return;
    const auto sol = nav_.solution();
    *fix_track_ = geodesy::dr_step(e_, *fix_track_, sol.vn_mps, sol.ve_mps, kDt);
  }

  // The fixed-interval smoother over the whole run (what `plansctl smooth` does with a stored
  // drive), compared with the truth at the sample times.
  void smooth_samples() {
    nav_.close_step();
    const auto record = nav_.take_steps();
    std::map<double, std::pair<nav::EpochSolution, nav::SmoothedEpoch>> at;
    for (const auto& chain : nav::chains(record)) {
      const auto epochs = nav::smooth(chain);
      for (std::size_t k = 0; k < epochs.size(); ++k) {
        at.insert_or_assign(epochs[k].t_s, std::pair{nav::smoothed_solution(chain[k].solution, epochs[k]), epochs[k]});
      }
    }
    for (std::size_t i = 0; i < result_.samples.size(); ++i) {
      Sample& x = result_.samples[i];
      const auto found = at.find(x.t_s);
      if (found == at.end()) continue;
      const auto& [sol, epoch] = found->second;
      const auto err = offset(e_, sampled_truth_[i].position, {sol.lat_rad, sol.lon_rad, 0.0});
      x.smoothed = true;
      x.smoothed_north_m = err.north_m, x.smoothed_east_m = err.east_m;
      x.smoothed_heading_rad = wrap_pi(sampled_truth_[i].heading_rad - sol.heading_rad);
      const auto& p = epoch.p_smoothed;
      x.sp_nn = p(nav::kNorth, nav::kNorth), x.sp_ne = p(nav::kNorth, nav::kEast), x.sp_ee = p(nav::kEast, nav::kEast);
    }
  }

  Sample sample() const {
    const auto sol = nav_.solution();
    const auto err = offset(e_, truth_, sol.position);
    const auto& p = nav_.navigator().ekf().P();
    Sample out;
    out.t_s = t_;
    out.north_m = err.north_m, out.east_m = err.east_m;
    out.p_nn = p(nav::kNorth, nav::kNorth), out.p_ne = p(nav::kNorth, nav::kEast), out.p_ee = p(nav::kEast, nav::kEast);
    out.fix_error_m = fix_track_ ? distance(e_, truth_, *fix_track_) : -1.0;
    out.dr_error_m = distance(e_, truth_, dr_);
    out.heading_rad = wrap_pi(heading_ - sol.heading_rad);
    out.sigma_heading_rad = sol.sigma_heading_rad;
    out.gyro_heading_rad = wrap_pi(heading_ - gyro_out_);
    out.flux_heading_rad = flux_error_rad_;
    return out;
  }

  const Scenario& s_;
  const SensorModel& m_;
  const Environment& env_;
  RunOptions o_;
  nav::NavigatorConfig config_;
  geodesy::Ellipsoid e_;
  Gaussian n01_;
  double t_ = 0;
  geodesy::Position truth_;
  double heading_, speed_ = 0, step_distance_m_ = 0;
  std::optional<double> target_heading_;
  Terrain terrain_;
  Constellation constellation_;
  PassDetector detector_;
  nav::LateFixNavigator nav_;
  geodesy::Position start_estimate_, dr_;
  std::optional<geodesy::Position> fix_track_;
  // Sensor error processes.
  double misalignment_rad_ = 0, dg_heading_rad_ = 0, x5_ = 0;
  GaussMarkov gc_, drift_, odo_markov_, variation_, weather_;
  geomag::MagneticElements field_;
  double field_t_ = -1e9;
  geodesy::Position field_pos_;
  double odo_bias_ = 0, pulse_carry_ = 0;
  std::uint32_t pulses_ = 0;
  std::uint16_t sensor_ms_ = 0;
  double gyro_out_ = 0, flux_out_ = 0, flux_error_rad_ = 0;
  double hard_phase_ = 0, soft_phase_ = 0, flux_misalignment_rad_ = 0;
  double last_gnss_s_ = -1e9;
  std::deque<Moment> history_;
  std::deque<Pending> pending_;
  struct Truth {
    geodesy::Position position;
    double heading_rad;
  };
  std::vector<Truth> sampled_truth_;
  RunResult result_;
};

}  // namespace

namespace {
double position_nees(double n, double e, double p_nn, double p_ne, double p_ee) {
  const double det = p_nn * p_ee - p_ne * p_ne;
  if (!(det > 0)) return std::numeric_limits<double>::infinity();
  return (p_ee * n * n - 2 * p_ne * n * e + p_nn * e * e) / det;
}
}  // namespace

double Sample::nees() const { return position_nees(north_m, east_m, p_nn, p_ne, p_ee); }
double Sample::smoothed_nees() const {
  return position_nees(smoothed_north_m, smoothed_east_m, sp_nn, sp_ne, sp_ee);
}

Environment Environment::load(const Scenario& scenario) {
  return {geodata::load_magnetic_model(scenario.magnetic_model), geodata::load_default_elevation_map()};
}

nav::NavigatorConfig filter_config(const Scenario& s, const SensorModel& m) {
  nav::NavigatorConfig c;
  c.initial_mode = s.mode;
  c.dr.metres_per_pulse = s.metres_per_pulse;
  c.decimal_year = s.decimal_year;
  c.gyrocompass_error_rad = m.gyro.gc_sigma_equator_deg * deg;
  c.process.gyro_heading.tau_s = m.gyro.gc_tau_s;
  c.process.gyro_drift = {m.gyro.dg_drift_tau_s, std::pow(m.gyro.dg_drift_sigma_deg_per_h * deg / 3600.0, 2)};
  c.initial_drift_sigma_rad_per_s = m.gyro.dg_drift_sigma_deg_per_h * deg / 3600.0;
  // A gyrocompass starts with its own steady-state error and the residual misalignment (the truth's
  // x5 at t = 0), not the default 2°: at 65°N with the report's 1.0° a 2° start made the filter
  // trust its first fixes' heading information too little.
  if (s.mode == nav::GyroMode::gyrocompass) {
    c.initial_heading_sigma_rad =
        std::hypot(c.gyrocompass_error_rad / std::cos(s.lat_deg * deg), m.gyro.misalignment_sigma_deg * deg);
  }
  c.magnetic_noise.gimbal_coefficient_nt_s_per_m = m.flux.gimbal_nt_s_per_m;
  c.magnetic_noise.low_latitude_noise_rad = m.flux.static_field_noise_nt / c.magnetic_noise.low_latitude_field_nt;
  c.field_variation_nt = m.flux.field_variation_nt;
  // The calibration residuals' 1σ on a random heading: a·sin(θ + δ) has rms a/√2.
  c.deviation_residual_rad = std::sqrt(std::pow(m.flux.hard_iron_deg / std::sqrt(2.0), 2) +
                                       std::pow(m.flux.soft_iron_deg / std::sqrt(2.0), 2) +
                                       std::pow(m.flux.misalignment_deg, 2)) *
                             deg;
  c.transit_static_sigma_m = m.fixes.transit_static_sigma_m;
  c.transit_model.min_fix_elevation_rad = m.fixes.transit_min_elevation_deg * deg;
  c.transit_model.max_fix_elevation_rad = m.fixes.transit_max_elevation_deg * deg;
  c.gnss_sigma_per_hdop_m = m.fixes.gnss_sigma_per_hdop_m;
  c.gnss_velocity_sigma_mps = m.fixes.gnss_velocity_sigma_mps;
  return c;
}

RunResult simulate(const Scenario& scenario, const SensorModel& sensors, const Environment& env,
                   const RunOptions& options) {
  return Run(scenario, sensors, env, options).run();
}

}  // namespace plans::sim
