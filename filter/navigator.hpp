// The PLANS navigator: dead reckoning, the error-state EKF and the ten measurements joined into one
// closed-loop estimator (report §6; digest §7). Every input is a plain value with its time on one
// monotonic clock (seconds since an arbitrary origin), so the same code runs live, in replay and in
// simulation. No I/O, no threads, no wall clock.
//
// Closed loop: after every accepted update the position states x7/x8 are folded into the DR
// position, and x6 into the odometer scale; x5 is folded into the heading adjustment at the DG reset
// (every dg_reset_interval_s in directional-gyro mode, report §6.5). In gyrocompass mode x5 is the
// bounded Markov error of the gyrocompass and is never folded: the heading output is θ + x̂5.
#pragma once

#include <array>
#include <deque>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "filter/atmosphere.hpp"
#include "filter/calibration.hpp"
#include "filter/dead_reckoning.hpp"
#include "filter/ekf.hpp"
#include "filter/geomag.hpp"
#include "filter/measurements.hpp"
#include "filter/smoother.hpp"
#include "filter/terrain.hpp"
#include "filter/transit.hpp"

namespace plans::nav {

// The measurement types, for gating, counting and status.
// manual: an operator's position fix at a known point (POST /api/v1/fix).
enum class Fusion { map_baro, map_gnss_height, magnetic, drift, transit, gnss_position, gnss_velocity, manual };
inline constexpr int kFusionTypes = 8;
std::string_view name(Fusion f);

// The inputs whose silence is watched (timeouts in NavigatorConfig::sensor_timeout_s).
enum class Sensor { odometer, gyro, magnetic, baro, gnss };
inline constexpr int kSensors = 5;
std::string_view name(Sensor s);

struct NavigatorConfig {
  DeadReckoningConfig dr;
  ProcessModel process;
  GyroMode initial_mode = GyroMode::gyrocompass;
  double dg_fallback_latitude_deg = 80.0;  // above it gyrocompassing fails: the filter runs DG
  double dg_reset_interval_s = 3600.0;     // fold x5 into the heading adjustment (DG mode)
  double gyrocompass_error_rad = 1.0 * geodesy::deg;  // 1σ at the equator, grows as 1/cos(lat)
  // false: starting in DG mode without a heading; the first magnetic batch sets the heading
  // adjustment (report §6.5), and until then no magnetic update is made.
  bool heading_known_at_start = true;
  // Settle monitor for a settling gyrocompass (report §3.1): settled once the gyro heading stays
  // within settle_spread_rad for settle_window_s, or when the unit itself reports gyrocompass mode.
  // Until then there is no magnetic heading fusion.
  double settle_window_s = 600.0;
  double settle_spread_rad = 0.2 * geodesy::deg;
  // Odometer-invalid mode (amphibious, drifting ice: s7, t7): the position random walk that
  // replaces odometer speed, m²/s (1 m²/s: 1σ grows to 60 m in an hour).
  double odometer_invalid_walk_m2_per_s = 1.0;
  // A sensor silent for longer than this is reported stale, s: odometer, gyro, magnetic, baro, GNSS.
  std::array<double, kSensors> sensor_timeout_s{1.0, 1.0, 5.0, 120.0, 60.0};

  // Initial 1σ.
  double initial_position_sigma_m = 100.0;
  double initial_heading_sigma_rad = 2.0 * geodesy::deg;
  double initial_scale_sigma = 0.01;
  double initial_drift_sigma_rad_per_s = 4.848e-6;  // 1°/h

  // Magnetic heading (z3).
  MagneticNoise magnetic_noise;
  int magnetic_prefilter_samples = 60;
  double min_horizontal_field_nt = 1000.0;  // weaker: magnetic heading is not used (deweighted)
  // Temporal field variation (1σ, nT): the declination's Markov part x3 has M3 = (this / H)² +
  // deviation_residual_rad².
  double field_variation_nt = 100.0;
  // 1σ of the flux valve's deviation left after calibration (report §3.2: soft iron m2, hard iron m3,
  // misalignment m4), rad, ≥ 0. On a steady heading it is a bias the prefilter cannot average away;
  // where H is strong it outweighs variation / H (0.23° at 25 000 nT), and without it the filter trusts
  // the flux valve too much there (position NEES 9 at 30°N in the simulator, docs/filter-tuning.md).
  double deviation_residual_rad = 0.0;
  double decimal_year = 2026.0;             // for the magnetic model; set_decimal_year updates it
  // The model is evaluated again after this distance (m) or time (s). r km from a dip pole a step of
  // d km turns the declination by up to d/r rad: 500 m is 0.07° at 400 km, where H ≈ 1 000 nT and the
  // magnetic heading is deweighted; elsewhere far less.
  double field_refresh_m = 500.0;
  double field_refresh_s = 60.0;

  // Height (z1, z2).
  atmosphere::StandardAtmosphere atmosphere = atmosphere::StandardAtmosphere::icao();
  double map_baro_interval_s = 60.0;
  double map_baro_white_sigma_m = 20.0;
  // A land vehicle where the map shows sea floor is on the surface (sea ice, a frozen lake): map
  // heights below this are read as this, with the map's base σ, m above mean sea level.
  double map_floor_msl_m = 0.0;  // baro transducer ≈ 15 m, map quantisation 50/√12 m
  double gnss_sigma_per_vdop_m = 8.0;

  // Drift (z4): stationary in DG mode for this long gives one measurement.
  double drift_interval_s = 60.0;
  double drift_rate_sigma_rad_per_s = 2e-6;

  // GNSS (z7–z10) and Transit (z5, z6).
  double gnss_sigma_per_hdop_m = 5.0;
  double gnss_velocity_sigma_mps = 0.1;
  // The DR speed in velocity measurements and in the aiding is the distance over this window, not over
  // one odometer interval: one TRIO pulse in 0.25 s is 0.84 m/s. The remaining quantisation,
  // (metres per pulse / window)²/6, is added to the velocity measurements' noise.
  double speed_window_s = 2.0;
  double transit_static_sigma_m = 50.0;
  transit::TransitModel transit_model;
  double transit_max_age_s = 1800.0;  // how far back a fix's closest approach may lie

  // χ² gate per measurement type, in sigmas (≤ 0: no gate).
  std::array<double, kFusionTypes> gate_sigma{5, 5, 5, 5, 5, 5, 5, 5};

  // Calibrations (filter/calibration.hpp), applied to the raw inputs. The flux valve's deviation
  // curve corrects every magnetic heading (none: taken as it comes); the gyro misalignment
  // μ = true − gyro heading (rad, +cw) is added to every gyro heading. The odometer's calibrated
  // scale is dr.metres_per_pulse.
  std::optional<calibration::MagneticDeviation> magnetic_deviation;
  double gyro_misalignment_rad = 0;

  // The smoother's record (filter/smoother.hpp): an interval is closed at least at every whole
  // multiple of this on the filter's clock, s (≤ 0: only where an update is followed by a transition).
  double smoother_interval_s = 1.0;
};

// What the filter made of one position fix (GNSS or Transit-type), for the record of fixes.
struct FixReport {
  long sequence = 0;                // 1, 2, …: one per fix taken (the latest report's number)
  Fusion type = Fusion::gnss_position;  // gnss_position, transit or manual
  double t_s = 0;                   // the fix's time (a Transit fix's closest approach)
  double lat_rad = 0, lon_rad = 0;  // as received
  double sigma_m = 0;               // the horizontal 1σ the filter assumed (RMS of north and east), m
  // Fix − the filter's prediction (z − H·x̂), m, +north/+east; NaN when not compared.
  double innovation_north_m = 0, innovation_east_m = 0;
  double test_ratio = 0;  // the larger of the two: ≤ 1 passed the gate
  bool accepted = false;
  std::string reason;     // why it was not used; empty when accepted
};

struct FusionStatus {
  long accepted = 0;
  long rejected = 0;
  double last_innovation = 0;
  double last_test_ratio = 0;
};

struct SensorStatus {
  std::optional<double> last_s;  // time of the last input, none yet if empty
  bool stale = false;            // silent for longer than its timeout (or never heard)
};

struct NavigatorStatus {
  GyroMode mode = GyroMode::gyrocompass;
  bool gyro_settled = true;          // false while a settling gyrocompass is not yet settled
  bool heading_initialised = true;   // false until a DG start without heading has its heading
  bool odometer_invalid = false;     // odometer-invalid mode is on
  std::array<SensorStatus, kSensors> sensors{};
  bool dg_fallback = false;          // running DG because of latitude
  bool magnetic_deweighted = false;  // the field is too weak for magnetic heading here
  bool no_map = false;               // the last map read found no elevation data
  std::array<FusionStatus, kFusionTypes> fusion{};
  long dg_resets = 0;
  // The operator's gyro mode (Navigator::set_operator_mode), in place of the unit's; none: the unit's.
  std::optional<GyroMode> operator_mode;
};

// What the navigator believes: position, heading, speed and their 1σ.
struct Solution {
  double time_s = 0;
  geodesy::Position position;  // lat/lon rad; height_m above mean sea level
  double heading_rad = 0;      // [0, 2π), +cw from true north
  double speed_mps = 0;
  double vn_mps = 0, ve_mps = 0;
  double sigma_north_m = 0, sigma_east_m = 0, sigma_height_m = 0, sigma_heading_rad = 0;
};

// What survives a restart (storage snapshots): the DR solution, the filter's state and covariance,
// the corrections folded into the DR (heading adjustment, odometer scale), the gyro mode.
struct NavigatorState {
  double time_s = 0;                 // the navigator's clock when taken
  geodesy::Position position;        // DR position; height_m above mean sea level
  double heading_adjustment_rad = 0; // added to the gyro heading
  double metres_per_pulse = 0;       // the odometer scale in use (nominal × every folded x̂6)
  GyroMode mode = GyroMode::gyrocompass;  // the filter's mode (gyrocompass or directional)
  StateVector x = StateVector::Zero();
  StateMatrix P = StateMatrix::Zero();
  double height_msl_m = 0;           // the best height (what the receiver is told)
  bool heading_initialised = true;
};

class Navigator {
 public:
  // model and map may be null (no magnetic heading, no map); if given they must outlive the navigator.
  Navigator(const NavigatorConfig& config, const geodesy::Position& start, double start_time_s,
            const geomag::MagneticModel* model, const terrain::ElevationMap* map);
  // Resumes from a stored state at now_s (≥ state.time_s): the covariance is propagated at rest over
  // the gap with the process noise, so the uncertainty is honest (a DG gyro's heading error, for one,
  // keeps growing while the daemon is down). The odometer's next reading is a new baseline.
  static Navigator resume(const NavigatorConfig& config, const NavigatorState& state, double now_s,
                          const geomag::MagneticModel* model, const terrain::ElevationMap* map);
  NavigatorState state() const;

  // Gyro output: heading (rad, +cw from its north), the unit's mode and settle flag.
  void on_gyro(double t_s, double heading_rad, GyroMode unit_mode, bool fault = false);
  // Odometer reading: one DR step and one filter prediction. pitch_rad if an attitude sensor has it.
  DrStepResult on_odometer(double t_s, const OdometerReading& reading,
                           std::optional<double> pitch_rad = std::nullopt);
  // Flux-valve heading, rad clockwise from magnetic north (calibration already applied).
  void on_magnetic_heading(double t_s, double magnetic_heading_rad);
  // Static pressure, Pa.
  void on_baro(double t_s, double pressure_pa);
  // GNSS position: height above mean sea level; HDOP/VDOP (or pass σ/DOP-scale 1 with GST's σ).
  void on_gnss_position(double t_s, double lat_rad, double lon_rad, std::optional<double> height_msl_m,
                        double hdop, double vdop);
  // The same with the receiver's own 1σ (NMEA GST) instead of DOP scaling.
  struct GnssSigma {
    double north_m = 0, east_m = 0, up_m = 0;
  };
  void on_gnss_position(double t_s, double lat_rad, double lon_rad, std::optional<double> height_msl_m,
                        const GnssSigma& sigma);
  void on_gnss_velocity(double t_s, double vn_mps, double ve_mps);
  // A Transit-type fix with the pass description of $PPLTF. t_s is the time of closest approach, which
  // is in the past when the receiver reports it: the navigator compares the fix with the DR solution of
  // that time (carried forward by the DR displacement since, whose own heading and scale error enter the
  // H row) and builds the sensitivity from the velocity and height it supplied then. A fix older than
  // transit_max_age_s is rejected.
  void on_transit_fix(double t_s, double lat_rad, double lon_rad, double max_elevation_rad,
                      transit::Direction direction, transit::Side side,
                      std::optional<double> static_sigma_m = std::nullopt);

  // A manual position fix: the operator at a known point, lat/lon in rad, horizontal 1σ sigma_m (m,
  // > 0, the same north and east). Gated and reported like a GNSS fix (Fusion::manual, its own gate).
  // It is compared with the DR solution now: LateFixNavigator places a fix of the past at its time.
  void on_manual_fix(double t_s, double lat_rad, double lon_rad, double sigma_m);

  void set_decimal_year(double year) { config_.decimal_year = year; }
  // Odometer-invalid mode on (false) or off (true).
  void set_odometer_valid(bool valid);
  // The operator's gyro mode (gyrocompass or directional) in place of the mode the unit reports;
  // none: the unit's again. Above dg_fallback_latitude_deg the latitude fallback still wins over an
  // operator's gyrocompass (status().dg_fallback says so). settling or off are not a filter mode.
  void set_operator_mode(std::optional<GyroMode> mode);
  // A DG reset now (report §6.5): x̂5 folded into the heading adjustment. Only in directional mode:
  // false, and nothing done, in gyrocompass mode (there x5 is the gyrocompass's bounded error).
  bool reset_dg();
  // The operator's heading at the start: the heading adjustment set so that the heading now is
  // heading_rad (true, +cw), x5 restarted with 1σ sigma_rad. With the gyro heading last received.
  void set_heading(double heading_rad, double sigma_rad);
  // Advance the filter to t_s without an odometer reading (at rest, or odometer-invalid) and refresh
  // the sensors' staleness; the daemon calls it when the odometer falls silent.
  void on_time(double t_s);

  // Calibrations applied while running (a calibration drive's result, daemon/core/calibration_drive):
  // each replaces the configured one from the next input on, as NavigatorConfig describes them.
  // The deviation curve corrects every later magnetic heading (none: raw + declination).
  void set_magnetic_deviation(const std::optional<calibration::MagneticDeviation>& deviation);
  // μ = true − gyro heading (rad, +cw); the gyro heading held since the last reading moves with it.
  void set_gyro_misalignment(double misalignment_rad);
  // The odometer's calibrated scale (m/pulse, > 0): it replaces the scale the DR runs with, and the
  // corrections x̂6 folded into the old one so far, which were estimating the same error.
  void set_metres_per_pulse(double metres_per_pulse);
  // The latest gyro heading as the DR uses it: the gyro's output + μ (rad, [0, 2π)).
  double gyro_heading_rad() const { return gyro_heading_rad_; }

  Solution solution() const;
  // The velocity and height fed to the receiver (closed loop): the filter's estimates.
  struct Aiding {
    double vn_mps = 0, ve_mps = 0, height_msl_m = 0;
  };
  Aiding aiding() const;

  const NavigatorStatus& status() const { return status_; }
  // The latest position fix's outcome (none before the first).
  const std::optional<FixReport>& last_fix() const { return last_fix_; }
  const ErrorStateEkf& ekf() const { return ekf_; }
  // The configuration in force, with the calibrations applied (GET /api/v1/calibration).
  const NavigatorConfig& config() const { return config_; }

  // The smoother's record: the intervals closed since the last call (filter/smoother.hpp).
  std::vector<SmootherStep> take_steps() { return steps_.take_steps(); }
  // Closes the open interval now (at the end of a run, so that the record reaches its last moment).
  void close_step() { steps_.close(now_s_, ekf_, epoch_solution()); }
  const DeadReckoner& dead_reckoner() const { return dr_; }

 private:
  struct Applied {
    std::array<UpdateOutcome, 2> outcome{};  // the first two of the set
    bool any = false;                        // at least one accepted
  };
  Applied apply(Fusion type, std::initializer_list<ScalarMeasurement> set);
  void report_fix(Fusion type, double t_s, double lat_rad, double lon_rad, double sigma_m,
                  const Applied* applied, std::string reason);
  void feed_back();
  void dg_reset();
  void update_mode();
  // A position minus the DR position, in metres north and east at the DR position.
  struct Offset {
    double north_m, east_m;
  };
  Offset offset_from_dr(double lat_rad, double lon_rad) const;
  std::optional<terrain::MapHeight> map_height(double lat_rad, double lon_rad) const;
  ProcessModel process_model() const;
  void predict_to(double t_s, double distance_m, double heading_rad);
  void heard(Sensor s, double t_s);
  void refresh_staleness();
  void monitor_settling(double t_s, double heading_rad);
  bool heading_fusion_allowed() const;
  void update_speed(double t_s, double dt_s, double distance_m);
  SuppliedEstimate supplied_estimate() const;
  EpochSolution epoch_solution() const;
  void close_step_if_due();

  NavigatorConfig config_;
  const geomag::MagneticModel* model_;
  const terrain::ElevationMap* map_;
  DeadReckoner dr_;
  ErrorStateEkf ekf_;
  NavigatorStatus status_;
  HeadingPrefilter prefilter_;

  double now_s_;
  double gyro_heading_rad_ = 0;
  GyroMode unit_mode_;
  bool gyro_valid_ = false;
  double speed_mps_ = 0;      // DR speed S over the speed window
  struct Travel {
    double t_s, dt_s, distance_m;  // an odometer step ending at t_s
  };
  std::deque<Travel> speed_window_;  // the odometer steps inside the speed window
  double height_msl_m_ = 0;   // best height: map + x̂1 when the map answers, else baro + x̂2
  double last_map_baro_s_;
  double last_dg_reset_s_;
  std::optional<double> stationary_since_s_;
  double stationary_gyro_rad_ = 0;
  // What the filter did at each prediction, for fixes that refer to the past: the DR displacement
  // (Σ S·dt·cos θ, Σ S·dt·sin θ, m) up to then, the DR speed and heading, and what was supplied.
  struct Past {
    double t_s, north_m, east_m, speed_mps, heading_rad;
    Aiding aiding;
    SuppliedEstimate estimate;
    double heading_folded_rad;  // Σ of x̂5 folded into the adjustment by DG resets up to then
  };
  double heading_folded_rad_ = 0;
  struct FieldAt {
    double t_s;
    geodesy::Position at;
    double year;
    geomag::MagneticElements field;
  };
  std::optional<FieldAt> field_;  // the field last evaluated, where and when
  std::deque<Past> history_;
  double travelled_north_m_ = 0, travelled_east_m_ = 0;
  struct HeadingSample {
    double t_s, heading_rad;
  };
  std::vector<HeadingSample> settle_window_;
  std::optional<FixReport> last_fix_;
  std::optional<GyroMode> operator_mode_;
  StepRecorder steps_;
};

}  // namespace plans::nav
