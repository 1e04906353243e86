// Sensor calibrations run before a mission: the flux valve's deviation curve from a calibration
// circle (report §3.2.2), and the odometer scale factor and gyro misalignment from a survey drive
// between two surveyed points (report §3.1.1). Values in, values out: the results are plain structs
// that the DR and the filter apply later.
//
// Conventions:
//  - Angles in radians. Headings clockwise from true north, except a raw flux-valve heading, which
//    is clockwise from magnetic north. Input headings may be in any range (2π-periodic); output
//    headings are in [0, 2π); angle differences (deviation, misalignment, phases) are in (−π, π].
//  - Declination D positive east of true north, as filter/geomag.hpp gives it: true = magnetic + D.
//    The report's Ottawa calibration ("subtract the 13.5° variation from magnetic − gyro") is
//    D = −13.5°.
//  - Deviation d = raw magnetic + D − true heading: the flux valve's error, + when it reads
//    clockwise of the truth. Before calibration it is −x3 (the filter's true − magnetic).
//  - Gyro misalignment μ = true heading − gyro heading, +cw (the filter's x5): add it to the gyro.
//  - Odometer scale ratio k = true distance / odometer distance: the new scale factor (m/pulse) is
//    the old one times k; k − 1 is the filter's x6 = (true − odometer speed)/odometer speed.
//
// Errors: a calibration the data cannot support is refused, never thrown. The result carries an
// `error` message (empty when accepted) that names the failed check, the value found and the limit,
// together with whatever diagnostics were computed before the check, so an operator sees why and
// what to redo. Only an accepted result carries the calibration itself.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <string>

#include "filter/geodesy.hpp"

namespace plans::calibration {

// -------------------------------------------------------------------------------------------------
// Magnetic (flux-valve) calibration, report §3.2.2.

// One sample of the calibration circle, taken while the vehicle turns slowly and steadily.
struct MagneticSample {
  double gyro_heading_rad = 0;      // reference heading, +cw from true north (gyrocompass)
  double magnetic_heading_rad = 0;  // raw flux-valve heading, +cw from magnetic north (see options)
};

// A sinusoid amplitude·sin(n·θ + phase); amplitude ≥ 0, phase in (−π, π].
struct Sinusoid {
  double amplitude_rad = 0;
  double phase_rad = 0;
};

// The deviation curve, the first five Fourier terms of the report:
//   d(θ) = c0 + a1 sin θ + b1 cos θ + a2 sin 2θ + b2 cos 2θ        (rad)
// with θ the true heading at the calibration site, whose declination is site_declination_rad, so
// the coefficients compare directly with the report's table against heading. Hard and soft iron
// follow the vehicle's heading relative to magnetic north, θ − D, not its true heading; where the
// declination is D instead of the site's, the curve is therefore evaluated at
// θ − (D − site_declination_rad). This matters in the Arctic, where D changes by tens of degrees
// over a few hundred kilometres. The amplitudes are not transported: the hard-iron term grows as
// 1/H, and iron magnetised by the vertical field adds a once-per-turn term growing with tan(dip),
// so a calibration should be redone where the field differs much (the report's caveat, §3.2.2).
struct MagneticDeviation {
  double c0_rad = 0, a1_rad = 0, b1_rad = 0, a2_rad = 0, b2_rad = 0;
  double site_declination_rad = 0;

  // The report's physical terms. m4 = c0 is the constant: the sensor misalignment, plus the local
  // field anomaly m1 at the site and any constant gyro error during the circle (report's caveat).
  double misalignment_rad() const { return c0_rad; }
  Sinusoid hard_iron() const;  // m3 = amplitude·sin(θ + phase), period 360°: from (a1, b1)
  Sinusoid soft_iron() const;  // m2 = amplitude·sin(2θ + phase), period 180°: from (a2, b2)

  // d at true heading θ where the declination is D (rad, +east), wrapped to (−π, π].
  double deviation_rad(double true_heading_rad, double declination_rad) const;
  // The forward model (for simulation): what the flux valve reads, θ − D + d, in [0, 2π).
  double raw_magnetic_heading_rad(double true_heading_rad, double declination_rad) const;
  // The correction applied at run time, where only the raw heading θm is known: the true heading θ
  // solving θ = θm + D − d(θ), in [0, 2π). This is the "magnetic heading" the filter compares with
  // the gyro (z3). Solved by a safeguarded Newton iteration, exact to ~1e-12 rad whenever
  // 1 + d′ > 0 everywhere, which an accepted calibration guarantees (min_heading_slope).
  double corrected_heading_rad(double raw_magnetic_heading_rad, double declination_rad) const;
};

struct MagneticCalibrationOptions {
  // Declination at the calibration site, rad, +east (from the geomagnetic model).
  double declination_rad = 0;
  // False: the samples' magnetic headings are raw (from magnetic north) and D is added here.
  // True: the caller already added D (headings from true north); D is then only recorded for
  // transport to other sites.
  bool declination_already_removed = false;

  std::size_t min_samples = 72;
  // Coverage of the true heading: at least this fraction of the 36 10° bins must hold a sample, and
  // each of the sector_count equal sectors (12: 30° each) must hold one.
  double min_bin_fraction = 0.9;
  std::size_t sector_count = 12;
  // The fit's residual RMS (N − 5 degrees of freedom) must not exceed this: a larger one means the
  // drive was too rough (gimbal errors m5) or the curve is not of the report's form.
  double max_residual_rms_rad = 3.0 * geodesy::deg;
  // The raw heading must increase with the true heading, 1 + d′(θ) ≥ this everywhere, or the
  // correction has no unique inverse (a compass that stalls or runs backwards somewhere).
  double min_heading_slope = 0.25;
};

struct MagneticCalibration {
  std::optional<MagneticDeviation> deviation;  // present iff accepted
  std::string error;                           // empty iff accepted

  // Diagnostics, filled as far as the checks got (NaN when not computed).
  std::size_t sample_count = 0;
  double bin_fraction = 0;          // fraction of the 36 10° true-heading bins holding a sample
  std::size_t empty_sectors = 0;    // of sector_count
  double largest_gap_rad = 0;       // the widest true-heading interval without a sample
  double residual_rms_rad = std::numeric_limits<double>::quiet_NaN();
  double max_abs_residual_rad = std::numeric_limits<double>::quiet_NaN();
  // 1σ of c0, a1, b1, a2, b2 from the residuals (assumes white residuals: consecutive samples of a
  // real drive are correlated, so this is optimistic by √(correlation length in samples)).
  std::array<double, 5> coefficient_sigma_rad{};
  double min_heading_slope = std::numeric_limits<double>::quiet_NaN();  // min over θ of 1 + d′(θ)

  bool accepted() const { return error.empty(); }
};

// Fits the deviation curve by linear least squares against the true (gyro) heading. The gyro is the
// reference: its errors during the circle (< 1° in gyrocompass mode, report §3.2.2) go into the
// fit, a constant one into c0. The regressor is the true heading, not the magnetic one, because the
// report's curve is a five-term series in θ; in θm it would need higher harmonics (θm − θ reaches
// 27° in the report's example).
MagneticCalibration calibrate_magnetic(std::span<const MagneticSample> samples,
                                       const MagneticCalibrationOptions& options = {});

// -------------------------------------------------------------------------------------------------
// Odometer scale factor and gyro misalignment from a survey drive, report §3.1.1.

// One DR increment as the DR integrates it.
struct OdometerSample {
  double distance_m = 0;   // horizontal, at the nominal scale factor (C·F·cos p); − when reversing
  double heading_rad = 0;  // gyro heading over the increment, +cw from true north
};

struct SurveyDrive {
  // The two surveyed points, geodetic on WGS84, degrees.
  double start_lat_deg = 0, start_lon_deg = 0;
  double end_lat_deg = 0, end_lon_deg = 0;
  double height_m = 0;  // mean height of the drive above the ellipsoid (the DR's Rn + h, Re + h)
  std::span<const OdometerSample> track;  // start → end, in order (not owned)
};

struct SurveyCalibrationOptions {
  // The report's drives were "more than a kilometre": a shorter one leaves the survey and stopping
  // errors (metres) too large against the distance.
  double min_surveyed_distance_m = 1000.0;
  // DR net displacement / DR path length. Errors that are not a constant scale and rotation (gyro
  // drift, slippage noise) accumulate along the path, while the signal is the net displacement; a
  // loop or an out-and-back drive also has no well-defined closure.
  double min_straightness = 0.5;
  // Sanity limits on the answer: beyond them the points are likely swapped, mistyped, or the
  // nominal scale factor is the wrong one (0.2094 vs 0.0027 m/pulse).
  double max_scale_error = 0.2;                            // |k − 1|
  double max_misalignment_rad = 10.0 * geodesy::deg;       // |μ|
};

struct SurveyCorrection {
  double scale_ratio = 1;       // k: new scale = old × k; the filter's x6 = k − 1
  double misalignment_rad = 0;  // μ = true − gyro heading, +cw: add to the gyro heading (x5 sign)
};

struct SurveyCalibration {
  std::optional<SurveyCorrection> correction;  // present iff accepted
  std::string error;                           // empty iff accepted

  // Diagnostics (NaN when not computed). Azimuths of the geodesic from the start point, +cw from
  // true north, in (−π, π].
  double surveyed_distance_m = std::numeric_limits<double>::quiet_NaN();
  double surveyed_azimuth_rad = std::numeric_limits<double>::quiet_NaN();
  double dr_distance_m = std::numeric_limits<double>::quiet_NaN();  // start → nominal DR end
  double dr_azimuth_rad = std::numeric_limits<double>::quiet_NaN();
  double dr_path_length_m = std::numeric_limits<double>::quiet_NaN();  // Σ |distance_m|
  double dr_end_lat_deg = std::numeric_limits<double>::quiet_NaN();
  double dr_end_lon_deg = std::numeric_limits<double>::quiet_NaN();
  double misclosure_m = std::numeric_limits<double>::quiet_NaN();  // nominal DR end ↔ surveyed end
  double corrected_misclosure_m = std::numeric_limits<double>::quiet_NaN();  // after applying k, μ
  int iterations = 0;

  bool accepted() const { return error.empty(); }
};

// Assumes the scale error and the misalignment are constant over the drive. Then the true track is
// the DR track rotated by μ and scaled by k about the start point, and k = surveyed / DR distance,
// μ = surveyed − DR azimuth (start → end geodesics). On the ellipsoid that is exact only in the
// plane limit, so the estimate is refined: the track is re-integrated with dr_step (WGS84) using
// k·distance and heading + μ, and k, μ are corrected by the same ratio and difference until the
// corrected DR ends on the surveyed point (the first iteration is the closed form, off by ~1e-4° at
// 65°N over 7 km and ~0.01° within 20 km of the pole; 3–4 iterations, ~10 near the pole). The
// answer is thus consistent with the DR the product runs, at any latitude. Slippage on the drive's
// surface is part of k (the report drove on smooth hard surfaces); a heading error that changes
// during the drive (gyro drift) enters μ as its mean over the distance, so drive after the gyro has
// settled.
SurveyCalibration calibrate_survey(const SurveyDrive& drive,
                                   const SurveyCalibrationOptions& options = {});

}  // namespace plans::calibration
