// The calibration drives an operator runs on a live plansd (report §3.1.1, §3.2.2): the procedure
// around the math of filter/calibration.hpp. The filter thread feeds it (FilterCore's dispatch) with
// what it needs while a drive is open; the operator starts and stops it (API, on the filter thread);
// at the stop the data are fitted and the caller stores and applies an accepted result.
//
//  - Magnetic swing: while the vehicle drives one or two slow full circles, every raw flux-valve
//    heading is paired with the reference heading at its time (the gyro heading as the DR uses it:
//    the gyro's output + the gyro misalignment in force + the DR's heading adjustment), interpolated
//    between the gyro readings around it so that the turn does not bias the pair (3°/s × 0.1 s is
//    0.3°). The stop fits the 5-term deviation curve with the declination of the magnetic model
//    at the site (where the swing started).
//  - Survey drive: from the first surveyed point to the second (≥ 1 km), every DR increment at the
//    odometer scale in force (the calibrated one, not the filter's running refinement of it) with
//    the gyro heading + the misalignment in force. The stop finds the scale ratio k and the
//    misalignment μ relative to what is in force: the new scale is the old × k, the new
//    misalignment the old + μ. A gyrocompass procedure: in directional-gyro mode the heading has no
//    north to be misaligned from, and the drive is refused.
//
// Angles rad unless the name says deg; times s on the filter's clock. No I/O, no JSON.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "filter/calibration.hpp"
#include "filter/dead_reckoning.hpp"

namespace plans::daemon {

class FilterCore;

// A command the procedure cannot take now (start twice, stop without start, no filter yet): 409.
// A drive whose data the fit refuses is not an exception but a result that is not accepted.
struct DriveRefused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// What the magnetic swing's stop found.
struct MagneticDriveResult {
  calibration::MagneticCalibration fit;  // accepted() or the reason, and the diagnostics
  double site_lat_deg = 0, site_lon_deg = 0;
  double declination_rad = 0;  // at the site, from the filter's magnetic model, +east
  double duration_s = 0;       // start to stop
  std::size_t bins_filled = 0; // of 36 10° true-heading bins
};

// What the survey drive's stop found, and the values to apply when accepted.
struct SurveyDriveResult {
  calibration::SurveyCalibration fit;
  double duration_s = 0;
  std::size_t increments = 0;         // DR increments collected
  long odometer_gaps = 0;             // readings the DR did not integrate (fault, gap, glitch)
  double old_metres_per_pulse = 0, new_metres_per_pulse = 0;
  double old_misalignment_rad = 0, new_misalignment_rad = 0;
  bool accepted() const { return fit.accepted(); }
};

class CalibrationDrive {
 public:
  // Inputs from the filter thread (cheap no-ops while no drive is open).
  // reference_heading_rad: the gyro heading as the DR uses it (+cw from true north).
  void on_gyro(double t_s, double reference_heading_rad);
  void on_flux(double t_s, double raw_magnetic_heading_rad);
  // One odometer reading's DR step; scale_in_force_mpp / running_mpp converts the step's distance
  // to the scale in force; heading_without_adjustment_rad is the gyro heading + μ in force.
  void on_odometer(const nav::DrStepResult& step, double scale_in_force_mpp, double running_mpp,
                   double heading_without_adjustment_rad);

  bool magnetic_open() const { return magnetic_.has_value(); }
  bool survey_open() const { return survey_.has_value(); }

  // The procedure. Throws DriveRefused (409) with the reason.
  void start_magnetic(double t_s, double site_lat_deg, double site_lon_deg, double declination_rad);
  MagneticDriveResult stop_magnetic(double t_s, const calibration::MagneticCalibrationOptions& options = {});
  void cancel_magnetic();
  std::size_t magnetic_samples() const { return magnetic_ ? magnetic_->samples.size() : 0; }

  void start_survey(double t_s, double lat_deg, double lon_deg, double height_m, double metres_per_pulse,
                    double misalignment_rad);
  SurveyDriveResult stop_survey(double t_s, double lat_deg, double lon_deg, double height_m,
                                const calibration::SurveyCalibrationOptions& options = {});
  void cancel_survey();

 private:
  struct Magnetic {
    double start_s, lat_deg, lon_deg, declination_rad;
    std::vector<calibration::MagneticSample> samples;
    std::vector<std::pair<double, double>> pending;  // flux readings (t, raw) waiting for the next gyro
  };
  struct Survey {
    double start_s, lat_deg, lon_deg, height_m, metres_per_pulse, misalignment_rad;
    std::vector<calibration::OdometerSample> track;
    long gaps = 0;
  };
  struct GyroAt {
    double t_s, heading_rad;
  };
  std::optional<GyroAt> last_gyro_;
  std::optional<Magnetic> magnetic_;
  std::optional<Survey> survey_;
};

// The procedure on a running FilterCore (on the filter thread): the site, the declination and what
// is in force come from the core, an accepted result is applied to it at once (the caller stores it).
// Throws DriveRefused (409) when the filter has not started, has no magnetic model (swing), runs in
// directional-gyro mode (survey), or the drive is not in the state the command needs.
struct MagneticStart {
  double site_lat_deg = 0, site_lon_deg = 0, declination_rad = 0;
};
MagneticStart start_magnetic_drive(FilterCore& core);
MagneticDriveResult stop_magnetic_drive(FilterCore& core);
void cancel_magnetic_drive(FilterCore& core);
void start_survey_drive(FilterCore& core, double lat_deg, double lon_deg);
SurveyDriveResult stop_survey_drive(FilterCore& core, double lat_deg, double lon_deg);

}  // namespace plans::daemon
