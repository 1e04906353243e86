#include "daemon/core/calibration_drive.hpp"

#include <cmath>

#include "daemon/core/filter_core.hpp"

namespace plans::daemon {

namespace {

using geodesy::deg;

// A flux reading further than this from a gyro reading on either side is not paired: the gyro fell
// silent, and an interpolation across the gap would guess the heading.
constexpr double kMaxGyroGap_s = 1.0;

double wrap_pi(double a) { return std::remainder(a, 2 * geodesy::pi); }

}  // namespace

void CalibrationDrive::on_gyro(double t_s, double reference_heading_rad) {
  if (magnetic_ && last_gyro_) {
    auto& m = *magnetic_;
    const GyroAt before = *last_gyro_;
    std::erase_if(m.pending, [&](const std::pair<double, double>& flux) {
      const auto [t, raw] = flux;
      if (t > t_s) return false;  // wait for a gyro reading after it
      if (t < before.t_s || t_s - before.t_s > kMaxGyroGap_s) return true;
      const double span = t_s - before.t_s;
      const double u = span > 0 ? (t - before.t_s) / span : 1.0;
      const double heading = before.heading_rad + u * wrap_pi(reference_heading_rad - before.heading_rad);
      m.samples.push_back({heading, raw});
      return true;
    });
  }
  last_gyro_ = GyroAt{t_s, reference_heading_rad};
}

void CalibrationDrive::on_flux(double t_s, double raw_magnetic_heading_rad) {
  if (!magnetic_) return;
  // A reading at the time of the last gyro reading pairs with it at once; later ones wait.
  if (last_gyro_ && last_gyro_->t_s == t_s) {
    magnetic_->samples.push_back({last_gyro_->heading_rad, raw_magnetic_heading_rad});
    return;
  }
  magnetic_->pending.emplace_back(t_s, raw_magnetic_heading_rad);
}

void CalibrationDrive::on_odometer(const nav::DrStepResult& step, double scale_in_force_mpp, double running_mpp,
                                   double heading_without_adjustment_rad) {
  if (!survey_) return;
  if (step.outcome != nav::DrOutcome::integrated) {
    // The first reading after the start only sets the baseline; any later miss loses distance.
    if (step.outcome != nav::DrOutcome::baseline || !survey_->track.empty()) ++survey_->gaps;
    return;
  }
  const double distance = running_mpp > 0 ? step.distance_m * scale_in_force_mpp / running_mpp : step.distance_m;
  survey_->track.push_back({distance, heading_without_adjustment_rad});
}

void CalibrationDrive::start_magnetic(double t_s, double site_lat_deg, double site_lon_deg, double declination_rad) {
  if (magnetic_) throw DriveRefused("a magnetic swing is already collecting (stop or cancel it first)");
  magnetic_ = Magnetic{t_s, site_lat_deg, site_lon_deg, declination_rad, {}, {}};
}

MagneticDriveResult CalibrationDrive::stop_magnetic(double t_s, const calibration::MagneticCalibrationOptions& options) {
  if (!magnetic_) throw DriveRefused("no magnetic swing is collecting (start one first)");
  Magnetic m = std::move(*magnetic_);
  magnetic_.reset();
  calibration::MagneticCalibrationOptions o = options;
  o.declination_rad = m.declination_rad;
  o.declination_already_removed = false;
  MagneticDriveResult r;
  r.fit = calibration::calibrate_magnetic(m.samples, o);
  r.site_lat_deg = m.lat_deg, r.site_lon_deg = m.lon_deg;
  r.declination_rad = m.declination_rad;
  r.duration_s = t_s - m.start_s;
  r.bins_filled = static_cast<std::size_t>(std::lround(r.fit.bin_fraction * 36.0));
  return r;
}

void CalibrationDrive::cancel_magnetic() {
  if (!magnetic_) throw DriveRefused("no magnetic swing is collecting: nothing to cancel");
  magnetic_.reset();
}

void CalibrationDrive::start_survey(double t_s, double lat_deg, double lon_deg, double height_m,
                                    double metres_per_pulse, double misalignment_rad) {
  if (survey_) throw DriveRefused("a survey drive is already collecting (stop or cancel it first)");
  survey_ = Survey{t_s, lat_deg, lon_deg, height_m, metres_per_pulse, misalignment_rad, {}, 0};
}

SurveyDriveResult CalibrationDrive::stop_survey(double t_s, double lat_deg, double lon_deg, double height_m,
                                                const calibration::SurveyCalibrationOptions& options) {
  if (!survey_) throw DriveRefused("no survey drive is collecting (start one at the first surveyed point)");
  Survey s = std::move(*survey_);
  survey_.reset();
  calibration::SurveyDrive drive;
  drive.start_lat_deg = s.lat_deg, drive.start_lon_deg = s.lon_deg;
  drive.end_lat_deg = lat_deg, drive.end_lon_deg = lon_deg;
  drive.height_m = 0.5 * (s.height_m + height_m);
  drive.track = s.track;
  SurveyDriveResult r;
  r.fit = calibration::calibrate_survey(drive, options);
  r.duration_s = t_s - s.start_s;
  r.increments = s.track.size();
  r.odometer_gaps = s.gaps;
  r.old_metres_per_pulse = s.metres_per_pulse;
  r.old_misalignment_rad = s.misalignment_rad;
  if (r.fit.accepted() && s.gaps > 0) {
    // The DR lost distance the fit cannot know of: its scale would absorb it.
    r.fit.error = "the odometer missed " + std::to_string(s.gaps) +
                  " reading(s) during the drive (fault, gap or glitch): distance was lost; drive again";
    r.fit.correction.reset();
  }
  if (r.fit.accepted()) {
    r.new_metres_per_pulse = s.metres_per_pulse * r.fit.correction->scale_ratio;
    r.new_misalignment_rad = wrap_pi(s.misalignment_rad + r.fit.correction->misalignment_rad);
  }
  return r;
}

void CalibrationDrive::cancel_survey() {
  if (!survey_) throw DriveRefused("no survey drive is collecting: nothing to cancel");
  survey_.reset();
}

// -------------------------------------------------------------------------------------------------

namespace {

const nav::LateFixNavigator& running(const FilterCore& core) {
  const auto* nav = core.navigator();
  if (nav == nullptr || !core.now()) throw DriveRefused("the filter has not started yet (no start position): nothing to calibrate");
  return *nav;
}

}  // namespace

MagneticStart start_magnetic_drive(FilterCore& core) {
  const auto& nav = running(core);
  if (core.magnetic_model() == nullptr) throw DriveRefused("no magnetic model loaded: the declination at the site is unknown");
  if (core.calibration_drive().magnetic_open()) {
    throw DriveRefused("a magnetic swing is already collecting (stop or cancel it first)");
  }
  const auto sol = nav.solution();
  MagneticStart s;
  s.site_lat_deg = sol.position.lat_rad / deg, s.site_lon_deg = sol.position.lon_rad / deg;
  try {
    const auto field = core.magnetic_model()->evaluate(s.site_lat_deg, s.site_lon_deg, sol.position.height_m / 1000.0,
                                                       core.filter_config().decimal_year);
    s.declination_rad = field.declination_deg * deg;
  } catch (const geomag::OutOfRange& e) {
    throw DriveRefused(std::string("the magnetic model does not cover the site: ") + e.what());
  }
  core.calibration_drive().start_magnetic(bus::seconds(*core.now()), s.site_lat_deg, s.site_lon_deg, s.declination_rad);
  return s;
}

MagneticDriveResult stop_magnetic_drive(FilterCore& core) {
  if (!core.calibration_drive().magnetic_open()) throw DriveRefused("no magnetic swing is collecting (start one first)");
  running(core);
  auto r = core.calibration_drive().stop_magnetic(bus::seconds(*core.now()));
  if (r.fit.accepted()) core.apply_magnetic_deviation(*r.fit.deviation);
  return r;
}

void cancel_magnetic_drive(FilterCore& core) { core.calibration_drive().cancel_magnetic(); }

void start_survey_drive(FilterCore& core, double lat_deg, double lon_deg) {
  const auto& nav = running(core);
  if (nav.status().mode == nav::GyroMode::directional) {
    throw DriveRefused("the filter runs in directional-gyro mode: the survey drive calibrates a gyrocompass's misalignment");
  }
  const auto& config = core.filter_config();
  core.calibration_drive().start_survey(bus::seconds(*core.now()), lat_deg, lon_deg, nav.solution().position.height_m,
                                        config.dr.metres_per_pulse, config.gyro_misalignment_rad);
}

SurveyDriveResult stop_survey_drive(FilterCore& core, double lat_deg, double lon_deg) {
  if (!core.calibration_drive().survey_open()) {
    throw DriveRefused("no survey drive is collecting (start one at the first surveyed point)");
  }
  const auto& nav = running(core);
  auto r = core.calibration_drive().stop_survey(bus::seconds(*core.now()), lat_deg, lon_deg,
                                                nav.solution().position.height_m);
  if (r.accepted()) {
    core.apply_metres_per_pulse(r.new_metres_per_pulse);
    core.apply_gyro_misalignment(r.new_misalignment_rad);
  }
  return r;
}

}  // namespace plans::daemon
