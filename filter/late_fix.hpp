// Exact fusion of fixes that arrive late: a Navigator with a short replay log.
//
// A Transit-type receiver reports its fix some minutes after the pass's closest approach (TCA).
// Navigator::on_transit_fix compares such a fix with the DR solution of the TCA carried forward by
// the DR displacement since, modelling that displacement's error with the CURRENT heading and scale
// errors. In gyrocompass mode x5 is a Markov process with T5 = 1 h: over a 10-minute delay it moves by
// half its σ, so that model leaves out tens to hundreds of metres (the simulator measured position
// NEES 3.3 with a 10-minute delay against 2.2 with 30 s). This class removes the approximation:
// it keeps copies of the navigator every checkpoint_interval_s and a log of every input since, and
// fuses a late fix by going back to the checkpoint before its TCA, replaying the inputs up to the
// TCA, fusing the fix there (with the velocity and height the navigator supplied at that moment),
// and replaying the rest. The result is what the navigator would have computed had the fix arrived
// at its TCA, including DG resets and every other feedback in between.
//
// A fix older than NavigatorConfig::transit_max_age_s is refused and counted as rejected, as by the
// Navigator. The navigator inside keeps only a few seconds of its own history (the replay stops at
// the last input before the TCA), so a checkpoint stays small.
// Inputs must arrive in time order (the bus reorders them). Cost: a checkpoint is one Navigator copy
// (a few kB) every 30 s; a late fix replays its delay's worth of inputs (≈ 5 ms for 10 minutes).
#pragma once

#include <deque>
#include <utility>
#include <optional>
#include <variant>

#include "filter/navigator.hpp"

namespace plans::nav {

struct LateFixConfig {
  double checkpoint_interval_s = 30.0;
};

class LateFixNavigator {
 public:
  LateFixNavigator(const NavigatorConfig& config, const geodesy::Position& start, double start_time_s,
                   const geomag::MagneticModel* model, const terrain::ElevationMap* map,
                   const LateFixConfig& late = {});

  // Resumes from a stored state (Navigator::resume).
  static LateFixNavigator resume(const NavigatorConfig& config, const NavigatorState& state, double now_s,
                                 const geomag::MagneticModel* model, const terrain::ElevationMap* map,
                                 const LateFixConfig& late = {});
  NavigatorState state() const { return nav_.state(); }

  void on_gyro(double t_s, double heading_rad, GyroMode unit_mode, bool fault = false);
  DrStepResult on_odometer(double t_s, const OdometerReading& reading, std::optional<double> pitch_rad = std::nullopt);
  void on_magnetic_heading(double t_s, double magnetic_heading_rad);
  void on_baro(double t_s, double pressure_pa);
  void on_gnss_position(double t_s, double lat_rad, double lon_rad, std::optional<double> height_msl_m,
                        double hdop, double vdop);
  void on_gnss_position(double t_s, double lat_rad, double lon_rad, std::optional<double> height_msl_m,
                        const Navigator::GnssSigma& sigma);
  void on_gnss_velocity(double t_s, double vn_mps, double ve_mps);
  // t_s is the fix's time of closest approach; it may lie up to max_delay_s in the past.
  void on_transit_fix(double t_s, double lat_rad, double lon_rad, double max_elevation_rad,
                      transit::Direction direction, transit::Side side,
                      std::optional<double> static_sigma_m = std::nullopt);
  // An operator's manual fix (Navigator::on_manual_fix) at t_s, which may lie in the past down to
  // earliest_fix_s() (exclusive): then it is fused where it belongs, by replay, like a late Transit
  // fix. False, and nothing done, for an older one (the caller says why).
  bool on_manual_fix(double t_s, double lat_rad, double lon_rad, double sigma_m);
  // The oldest time a fix may have: the replay reaches back to the oldest checkpoint, and no further
  // than NavigatorConfig::transit_max_age_s.
  double earliest_fix_s() const;
  void on_time(double t_s);
  void set_odometer_valid(bool valid);
  void set_decimal_year(double year);
  // Operator commands (Navigator's), logged like inputs so that a replay repeats them.
  void set_operator_mode(std::optional<GyroMode> mode);
  bool reset_dg();
  void set_heading(double heading_rad, double sigma_rad);
  // Calibrations applied while running (Navigator's setters), logged like inputs so that a late
  // fix's replay from an older checkpoint applies them again at the moment they came.
  void set_magnetic_deviation(const std::optional<calibration::MagneticDeviation>& deviation);
  void set_gyro_misalignment(double misalignment_rad);
  void set_metres_per_pulse(double metres_per_pulse);

  const Navigator& navigator() const { return nav_; }
  Solution solution() const { return nav_.solution(); }
  Navigator::Aiding aiding() const { return nav_.aiding(); }
  const NavigatorStatus& status() const { return nav_.status(); }
  // The latest position fix's outcome as it was fused (a late Transit fix's from its replay; a fix
  // replayed again later keeps the report it was given when it came). Numbered 1, 2, … here.
  const std::optional<FixReport>& last_fix() const { return last_fix_; }
  long replays() const { return replays_; }  // late fixes fused by replay
  // The smoother's record since the last call (Navigator::take_steps). A replay records the intervals
  // after its checkpoint again, with the sequence numbers they had: the later record replaces the
  // earlier (nav::chains).
  std::vector<SmootherStep> take_steps() { return std::exchange(steps_, {}); }
  // Closes the navigator's open interval (end of a run).
  void close_step();
  std::size_t log_size() const { return log_.size(); }

 private:
  struct Gyro { double heading_rad; GyroMode mode; bool fault; };
  struct Odometer { OdometerReading reading; std::optional<double> pitch_rad; };
  struct Magnetic { double heading_rad; };
  struct Baro { double pressure_pa; };
  struct GnssDop { double lat_rad, lon_rad; std::optional<double> height_msl_m; double hdop, vdop; };
  struct GnssSig { double lat_rad, lon_rad; std::optional<double> height_msl_m; Navigator::GnssSigma sigma; };
  struct GnssVel { double vn_mps, ve_mps; };
  struct Transit {
    double lat_rad, lon_rad, max_elevation_rad;
    transit::Direction direction;
    transit::Side side;
    std::optional<double> static_sigma_m;
  };
  struct Manual { double lat_rad, lon_rad, sigma_m; };
  struct Time {};
  struct OdometerValid { bool valid; };
  struct DecimalYear { double year; };
  struct OperatorMode { std::optional<GyroMode> mode; };
  struct DgReset {};
  struct Heading { double heading_rad, sigma_rad; };
  struct MagneticDeviation { std::optional<calibration::MagneticDeviation> deviation; };
  struct GyroMisalignment { double rad; };
  struct MetresPerPulse { double metres; };
  using Kind = std::variant<Gyro, Odometer, Magnetic, Baro, GnssDop, GnssSig, GnssVel, Transit, Manual, Time,
                            OdometerValid, DecimalYear, OperatorMode, DgReset, Heading, MagneticDeviation,
                            GyroMisalignment, MetresPerPulse>;
  struct Input {
    double t_s;
    Kind kind;
  };
  struct Checkpoint {
    double t_s;  // the navigator after every input with t ≤ t_s
    Navigator nav;
  };

  // Logs and applies one input at t_s (checkpointing first when time has moved on).
  void take(double t_s, Kind kind);
  static void apply(Navigator& nav, const Input& in);
  void checkpoint_if_due(double t_s);
  // Fuses a fix of time t_s: at once when `now` (nothing logged after it), else by replay from the
  // checkpoint before it, inserted after the last input at or before t_s.
  void fuse_at(double t_s, Kind fix, bool now);
  void record_fix(const std::optional<FixReport>& report);
  void prune();
  void collect(Navigator& nav);  // the navigator's new intervals into steps_

  Navigator nav_;
  LateFixConfig late_;
  double max_delay_s_;
  std::deque<Input> log_;
  std::deque<Checkpoint> checkpoints_;
  double last_t_s_;
  long replays_ = 0;
  std::optional<FixReport> last_fix_;
  std::vector<SmootherStep> steps_;
};

}  // namespace plans::nav
