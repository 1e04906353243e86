// One simulated run: a true trajectory, sensors with the report's error models (sim/sensor_model.hpp),
// a Transit-type constellation whose fixes are solved with the velocity and height the filter
// supplied (closed loop, report §3.4), GNSS in windows, and the real Navigator fed with it all.
// The run samples the errors of PLANS, of pure dead reckoning, of the fixes ("Transit position":
// fixes dead-reckoned between fixes with the filter's velocity), of the gyro and of the flux valve.
//
// Time: seconds since the start of the run on the simulation's own clock; the filter runs at 4 Hz.
// Errors: truth − estimate, metres north/east at the estimate, headings rad.
#pragma once

#include <cstdint>
#include <vector>

#include "filter/geomag.hpp"
#include "filter/navigator.hpp"
#include "filter/terrain.hpp"
#include "sim/scenario.hpp"
#include "sim/sensor_model.hpp"

namespace plans::sim {

// The shared, immutable data a run needs: the scenario's magnetic model and the elevation map.
struct Environment {
  geomag::MagneticModel model;
  terrain::ElevationMap map;
  // Loads the scenario's model and the default map from the data directory (geodata).
  static Environment load(const Scenario& scenario);
};

struct GnssReading {
  double lat_rad = 0, lon_rad = 0, height_msl_m = 0;
  double hdop = 1, vdop = 1;
  double vn_mps = 0, ve_mps = 0;
  double sigma_north_m = 0, sigma_east_m = 0, sigma_up_m = 0;  // what a GST would say
};

struct TransitReport {
  double tca_s = 0;  // time of closest approach (the report comes later)
  double lat_rad = 0, lon_rad = 0;
  double max_elevation_rad = 0;
  transit::Direction direction = transit::Direction::northbound;
  transit::Side side = transit::Side::east;
  double sigma_m = 0;  // static 1σ the receiver claims
};

// Everything the sensors emit, for a session recorder. The Monte Carlo runs without one.
class SensorSink {
 public:
  virtual ~SensorSink() = default;
  virtual void odometer(double t_s, const nav::OdometerReading& reading) = 0;
  virtual void gyro(double t_s, double heading_rad, nav::GyroMode mode, bool settled) = 0;
  virtual void fluxvalve(double t_s, double magnetic_heading_rad) = 0;
  virtual void baro(double t_s, double pressure_pa, double temperature_c) = 0;
  virtual void gnss(double t_s, const GnssReading& fix) = 0;
  virtual void transit(double t_s, const TransitReport& fix) = 0;  // t_s: when it is reported
  virtual void truth(double t_s, const geodesy::Position& position, double heading_rad,
                     double speed_mps) = 0;  // once a second
};

struct Sample {
  double t_s = 0;
  double north_m = 0, east_m = 0;  // PLANS position error
  double p_nn = 0, p_ne = 0, p_ee = 0;  // the filter's position covariance, m²
  double fix_error_m = -1;              // "Transit position" error; < 0 before the first fix
  double dr_error_m = 0;
  double heading_rad = 0;               // PLANS heading error
  double sigma_heading_rad = 0;
  double gyro_heading_rad = 0, flux_heading_rad = 0;
  // The smoothed track's errors and covariance at this time (filter/smoother.hpp), once the run is
  // over; smoothed false if the smoother's record has no epoch at the sample's time.
  bool smoothed = false;
  double smoothed_north_m = 0, smoothed_east_m = 0, smoothed_heading_rad = 0;
  double sp_nn = 0, sp_ne = 0, sp_ee = 0;
  double nees() const;                  // of the position states
  double smoothed_nees() const;
};

struct RunResult {
  std::vector<Sample> samples;
  int passes = 0;          // passes seen above the mask
  int passes_untracked = 0;  // of those, passes lost while the receiver tracked another satellite
  int fixes_reported = 0;  // usable passes the receiver solved and reported
  int fixes_accepted = 0;  // Transit updates the filter accepted (two per fix)
  std::vector<double> fix_times_s;  // closest approach of each reported fix
  nav::NavigatorStatus status;      // at the end
};

struct RunOptions {
  double hours = 24.0;
  double sample_interval_s = 60.0;
  std::uint64_t seed = 1;
  SensorSink* sink = nullptr;
};

// The filter configured for the scenario's sensors: the same U, pickoff, gyro σ and epoch.
nav::NavigatorConfig filter_config(const Scenario& scenario, const SensorModel& sensors);

RunResult simulate(const Scenario& scenario, const SensorModel& sensors, const Environment& env,
                   const RunOptions& options);

}  // namespace plans::sim
