// The filter thread's work, without the thread: measurements in time order in, the navigator run on
// them, sensor health kept, snapshots and 1 Hz track points out. No I/O and no clock of its own, so
// the live daemon and a replay run exactly this code (a replay on the recording's virtual clock).
#pragma once

#include <array>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "bus/measurement.hpp"
#include "bus/snapshot.hpp"
#include "daemon/core/calibration_drive.hpp"
#include "filter/late_fix.hpp"

namespace plans::daemon {

struct CoreConfig {
  nav::NavigatorConfig filter;
  nav::LateFixConfig late;
  // Where the vehicle starts (an operator's entry). The filter starts there at once (the first
  // measurement, or live the first tick of the clock without one); without it, at the first GNSS or
  // Transit-type fix.
  std::optional<geodesy::Position> start;
  // The sensors the configuration says are connected (plansd: with [can] enabled the odometer, gyro,
  // flux valve and barometer; with a [receiver] device the receiver). One never heard for longer
  // than its timeout (NavigatorConfig::sensor_timeout_s) is a problem: "gyro: never heard", a
  // fault for the odometer and gyro, degraded for the others. MAG3 and ATTITUDE are optional.
  std::vector<bus::SensorId> expected;
  double publish_interval_s = 0.1;  // snapshots, bus time
  double track_interval_s = 1.0;    // track points, bus time
  // A stored state to resume from (storage's decision), gap_s after it was taken: the filter
  // starts from it at the first measurement, its covariance grown over the gap.
  struct Resume {
    nav::NavigatorState state;
    double gap_s = 0;
  };
  std::optional<Resume> resume;
  std::string start_note = "cold start";  // what /health says about the start
  // The operator's modes when the filter is made (plansd: as last stored, storage/operator_modes.hpp):
  // kept as if entered before the start (set_gyro_mode, set_odometer_invalid).
  std::optional<nav::GyroMode> operator_gyro_mode;
  bool odometer_invalid = false;
  double state_interval_s = 60.0;         // the full state for storage, bus time
};

// One point of the fused track (the contract's track CSV and the track table).
struct TrackPoint {
  bus::BusTime bus_time;
  std::optional<bus::UtcTime> time;
  double lat_deg = 0, lon_deg = 0, height_m = 0;
  double heading_deg = 0, speed_mps = 0, vn_mps = 0, ve_mps = 0;
  double sigma_north_m = 0, sigma_east_m = 0, sigma_height_m = 0, sigma_heading_deg = 0;
  nav::GyroMode gyro_mode = nav::GyroMode::off;
  bus::Health health = bus::Health::fault;
};

// Something the filter did or saw that the record of events keeps (storage's event rows).
enum class CoreEventKind {
  mode_change,      // the filter's gyro mode changed (detail: from, to, why)
  dg_reset,         // a directional-gyro reset folded x̂5 into the heading adjustment
  sensor_fault,     // a sensor flagged a fault, or fell silent after being heard
  sensor_recovery,  // … and is good again
  odometer_invalid, // the operator turned odometer-invalid mode on or off
  start_position,   // the operator gave the start position (POST /api/v1/start)
};
std::string_view name(CoreEventKind kind);
struct CoreEvent {
  bus::BusTime bus_time;
  std::optional<bus::UtcTime> time;
  CoreEventKind kind = CoreEventKind::mode_change;
  std::string detail;  // for a person: which sensor, which modes, why
};

// An operator's command the filter will not carry out, and why (the API answers 409 for a conflict
// with the filter's state, 400 for a value it cannot take).
struct CommandRefused : std::runtime_error {
  enum class Why { conflict, invalid };
  CommandRefused(Why why_, const std::string& message) : std::runtime_error(message), why(why_) {}
  Why why;
};

// An operator's manual position fix at a known point (POST /api/v1/fix).
struct ManualFix {
  double lat_rad = 0, lon_rad = 0;  // WGS84
  double sigma_m = 0;               // horizontal 1σ the operator gives the point, m, > 0
  std::optional<bus::UtcTime> time; // when the vehicle was there; none: now
};
struct ManualFixOutcome {
  nav::FixReport report;            // as the fix sink got it
  std::optional<bus::UtcTime> time; // the fix's UTC (none before any UTC)
  bool started = false;             // the fix started the filter (compared with nothing)
};

// The operator's start position (POST /api/v1/start).
struct StartOutcome {
  bool started = false;         // the filter started now (else it starts at its first time)
  bool heading_applied = false; // the heading given was applied
  std::string note;             // why a heading was not applied; empty otherwise
};

// The filter's modes after an operator's command (POST /api/v1/mode, /dg-reset).
struct ModeState {
  bool started = false;                       // the filter runs (else: what it will start with)
  nav::GyroMode mode = nav::GyroMode::off;    // the filter's gyro mode now
  std::optional<nav::GyroMode> operator_mode; // the operator's choice; none: the unit's mode
  bool dg_fallback = false;   // directional because of latitude (wins over an operator's gyrocompass)
  bool odometer_invalid = false;
  long dg_resets = 0;
  std::string note;           // for a person: what the command did, e.g. the fallback winning
};

class FilterCore {
 public:
  using SnapshotSink = std::function<void(std::shared_ptr<const bus::Snapshot>)>;
  using TrackSink = std::function<void(const TrackPoint&)>;
  using StateSink = std::function<void(const nav::NavigatorState&, std::optional<bus::UtcTime>)>;
  // Every position fix taken once the filter runs, with its UTC (none until the receiver gave UTC).
  using FixSink = std::function<void(const nav::FixReport&, std::optional<bus::UtcTime>)>;
  using EventSink = std::function<void(const CoreEvent&)>;
  // The smoother's record (filter/smoother.hpp) as the filter closes each interval, with the UTC of
  // its end (none until the receiver gave UTC) and the health then. A late fix's replay sends the
  // intervals after its checkpoint again, with the sequence numbers they had.
  using StepSink = std::function<void(const nav::SmootherStep&, std::optional<bus::UtcTime>, bus::Health)>;

  // model and map may be null; if given they must outlive the core.
  FilterCore(CoreConfig config, const geomag::MagneticModel* model, const terrain::ElevationMap* map,
             SnapshotSink on_snapshot = {}, TrackSink on_track = {});

  // One measurement; times must not decrease (the Reorderer sees to it).
  void take(const bus::Measurement& m);
  // Live, when no measurement has come for a while: the filter advances to t (sensors go stale,
  // health says so) and a snapshot is published.
  void advance(bus::BusTime t);
  // Bus statistics to carry in the snapshots (set by whoever owns the queue).
  void set_bus_stats(const bus::BusStats& s) { bus_stats_ = s; }
  // The full navigator state every state_interval_s (storage's snapshots).
  void set_state_sink(StateSink sink) { on_state_ = std::move(sink); }
  void set_fix_sink(FixSink sink) { on_fix_ = std::move(sink); }
  void set_event_sink(EventSink sink) { on_event_ = std::move(sink); }
  void set_step_sink(StepSink sink) { on_step_ = std::move(sink); }
  // The state now, to the sink, and the smoother's open interval closed (at shutdown).
  void emit_state();
  // Health from outside the filter (storage's, and the links' counters for the snapshot).
  void set_external(bus::External e) { external_ = std::move(e); }
  // `last` (the snapshot last published) with what set_external gave brought in (storage, links, a
  // paced replay's counts) and its health assessed again; its solution as it was. For when the
  // filter's clock stands still (a held replay) and nothing else would publish the change.
  std::shared_ptr<const bus::Snapshot> with_external(const bus::Snapshot& last) const;
  // Live only: UTC = bus time + offset until the receiver gives UTC (the system clock's idea).
  void set_utc_fallback(std::chrono::microseconds utc_minus_bus) { utc_fallback_ = utc_minus_bus; }
  void clear_utc_fallback() { utc_fallback_.reset(); }

  // Operator commands, on the filter thread (FilterThread::call). Each says what it did as an event
  // (detail "operator: ..."), to the event sink; a fix goes to the fix sink. A refused command
  // throws CommandRefused and changes nothing.
  //
  // A manual fix, gated as Fusion::manual. Its time may lie in the past as far as the late-fix
  // replay reaches (LateFixNavigator::earliest_fix_s); a time more than kFutureTolerance_s ahead of
  // the filter's is refused. Before the filter has started it starts it there (like a first GNSS fix).
  ManualFixOutcome manual_fix(const ManualFix& fix);
  static constexpr double kFutureTolerance_s = 2.0;  // the filter runs up to a round behind the clock
  // The start position (height above mean sea level) and heading (rad, +cw from true north),
  // before the first fix: the filter starts there at once (at its first time if it has none yet).
  // Refused (conflict) once the filter runs.
  StartOutcome start(const geodesy::Position& p, std::optional<double> heading_rad);
  // The operator's gyro mode (gyrocompass or directional; none: the unit's again) and the
  // odometer-invalid mode. Before the filter has started they are kept and applied at its start.
  ModeState set_gyro_mode(std::optional<nav::GyroMode> mode);
  ModeState set_odometer_invalid(bool invalid);
  // A DG reset now. Refused (conflict) in gyrocompass mode and before the filter has started.
  ModeState dg_reset();
  ModeState mode_state() const;

  std::shared_ptr<const bus::Snapshot> snapshot() const;  // the state now
  bool initialised() const { return nav_.has_value(); }
  const nav::LateFixNavigator* navigator() const { return nav_ ? &*nav_ : nullptr; }
  std::optional<bus::BusTime> now() const { return now_; }
  const CoreConfig& config() const { return config_; }

  // Calibration drives (daemon/core/calibration_drive.hpp): the procedure the dispatch feeds, and the
  // calibrations applied to the running filter at once and to the configuration a later start uses.
  CalibrationDrive& calibration_drive() { return drive_; }
  const geomag::MagneticModel* magnetic_model() const { return model_; }
  const nav::NavigatorConfig& filter_config() const { return config_.filter; }
  std::optional<bus::UtcTime> utc_now() const { return now_ ? utc_at(*now_) : std::nullopt; }
  void apply_magnetic_deviation(const calibration::MagneticDeviation& deviation);
  void apply_gyro_misalignment(double misalignment_rad);
  void apply_metres_per_pulse(double metres_per_pulse);

 private:
  struct Health {
    std::uint64_t frames = 0, errors = 0;
    std::optional<bus::BusTime> last_good;
    std::deque<bus::BusTime> recent;  // good inputs in the last rate window
  };
  void count(bus::SensorId s, bool good, bus::BusTime t);
  void count_good(bus::SensorId s, bus::BusTime t);
  void dispatch(double t_s, const bus::Payload& p);
  void start_at(double t_s, const geodesy::Position& p, double sigma_m);
  // After the navigator is made: the gyro heard before and the operator's modes given before.
  void started();
  // After a command: the fixes and events it caused to their sinks, a snapshot published now.
  void after_command();
  // The configured start position or the stored state, at the first time seen.
  void start_if_configured(double t_s);
  std::optional<bus::UtcTime> utc_at(bus::BusTime t) const;
  void on_utc(bus::BusTime t, bus::UtcTime utc);
  void emit(bus::BusTime t);
  bus::Health assess(std::vector<std::string>& problems) const;
  void watch(bus::BusTime t);  // fixes and events since the last call, to their sinks
  void event(bus::BusTime t, CoreEventKind kind, std::string detail);
  // The fix that gave the filter its start position, to the fix sink (used whole, compared with nothing).
  nav::FixReport started_by_fix(nav::Fusion type, double t_s, double lat_rad, double lon_rad, double sigma_m);
  void flagged(bus::SensorId s, bool fault, bus::BusTime t);
  void drain_steps();  // the navigator's closed intervals to the step sink

  CoreConfig config_;
  const geomag::MagneticModel* model_;
  const terrain::ElevationMap* map_;
  SnapshotSink on_snapshot_;
  TrackSink on_track_;
  StateSink on_state_;
  FixSink on_fix_;
  EventSink on_event_;
  StepSink on_step_;
  // What watch() saw last: the fix reported, the mode, DG resets, each watched sensor's silence, and
  // each sensor's own fault flag.
  long fixes_reported_ = 0;
  std::optional<nav::GyroMode> mode_;
  long dg_resets_ = 0;
  std::array<bool, nav::kSensors> silent_{};
  std::array<bool, bus::kSensorIds> flagged_{};
  bus::External external_;
  double last_state_s_ = -1e18;
  std::optional<nav::LateFixNavigator> nav_;
  std::array<Health, bus::kSensorIds> health_{};
  bus::BusStats bus_stats_;
  std::optional<bus::BusTime> now_, first_;  // the latest and the first time seen
  std::optional<std::chrono::microseconds> utc_offset_, utc_fallback_;  // UTC − bus time
  std::optional<bus::AttitudeSample> attitude_;
  std::optional<bus::BusTime> attitude_time_;
  std::optional<bus::BusTime> last_fix_;
  std::optional<bus::BusTime> last_gnss_fix_;  // accepted, or the one that started the filter
  long fixes_seen_ = 0;
  // The operator's modes, kept until the filter starts; and the last gyro reading before it, which a
  // start heading is relative to (the DR heading is the gyro's plus the adjustment).
  std::optional<nav::GyroMode> operator_mode_;
  bool odometer_invalid_ = false;
  std::optional<bus::GyroSample> gyro_;
  std::optional<double> gyro_s_;
  double last_publish_s_ = -1e18, last_track_s_ = -1e18, last_advance_s_ = 0;
  CalibrationDrive drive_;
};

// The contract's track CSV: header and one line per point (time ISO 8601 UTC).
std::string track_csv_header();
std::string track_csv_line(const TrackPoint& p);
// ISO 8601 UTC with milliseconds and Z.
std::string iso8601(bus::UtcTime t);

}  // namespace plans::daemon
