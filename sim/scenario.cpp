#include "sim/scenario.hpp"

#include <algorithm>
#include <cmath>

#include "filter/geodesy.hpp"
#include "sim/sensor_model.hpp"

namespace plans::sim {

namespace {

Scenario paper(std::string name, bool pole, nav::GyroMode mode, ReportFigures figures) {
  Scenario s;
  s.name = std::move(name);
  const char* gyro = mode == nav::GyroMode::gyrocompass ? "gyrocompass" : "directional gyro";
  if (pole) {
    // "Near the geomagnetic pole": the report cites Resolute (75°N, 261°E); its GC heading error of
    // 3.7° ≈ 1°/cos 74.3° puts the drive at about 74–75°N.
    s.lat_deg = 74.7, s.lon_deg = -95.0;
    s.profile = SpeedProfile::periodic;
    s.summary = std::string("report §7: near the 1985 magnetic pole (74.7N 95W), periodic speed, ") +
                gyro + ", Transit only, IGRF at 1985.5";
  } else {
    // The report's table shows 1.0° of gyrocompass error at 65°N where its text's 1°/cos(lat)
    // gives 2.4°: the comparison uses the gyro of the report's own simulation (docs/accuracy.md).
    if (mode == nav::GyroMode::gyrocompass) s.gyrocompass_sigma_at_start_deg = 1.0;
    s.summary = std::string("report §7: 65N 100W heading NE at 10 m/s, ") + gyro +
                ", Transit only, IGRF at 1985.5";
  }
  s.mode = mode;
  s.report = figures;
  return s;
}

// The calibration drives of an operator (docs/operations.md "Calibration drives"): at Ottawa, where
// the report calibrated (§3.2.2), with today's field (WMM2025, D ≈ −13°). The vehicle stands at
// the first surveyed point for a minute (the gyrocompass settled), drives 1.55 km straight NE at
// 5 m/s to the second and stands there, then drives two slow full circles clockwise (3 m/s, 3°/s:
// 120 s and 57 m radius each) and stops. The survey comes first so that the swing's reference, the
// gyro, is already aligned: the deviation's constant term would otherwise take the gyro's
// misalignment in. The errors are an uncalibrated installation's: hard iron 4°, soft iron 1.5°, the
// flux valve 1.2° and the gyro 0.6° misaligned, the odometer reading 1.5 % long.
Scenario calibration_session() {
  Scenario s;
  s.name = "calibration-drives";
  s.summary = "45.4N 75.7W (Ottawa): 1.55 km straight (survey drive), then two slow full circles "
              "(magnetic swing); uncalibrated errors set and written to calibration_truth.json; WMM2025 at 2026.5";
  s.lat_deg = 45.4, s.lon_deg = -75.7, s.heading_deg = 30.0;
  s.mode = nav::GyroMode::gyrocompass;
  s.magnetic_model = "wmm2025";
  s.decimal_year = 2026.5;
  s.transit = false;
  s.speed_points = {{0, 0}, {60, 0}, {70, 5}, {370, 5}, {380, 0}, {420, 0}, {430, 3}, {670, 3}, {680, 0}};
  s.turn_rate_deg_per_s = 3.0;
  // Full turns as targets 120° apart (a turn takes the shorter way): 40 s each at 3°/s.
  for (int k = 1; k <= 6; ++k) s.turns.push_back({430.0 + 40.0 * (k - 1), s.heading_deg + 120.0 * k});
  CalibrationTruth t;
  t.hard_iron_deg = 4.0, t.hard_iron_phase_deg = 35.0;
  t.soft_iron_deg = 1.5, t.soft_iron_phase_deg = -70.0;
  t.flux_misalignment_deg = 1.2;
  t.gyro_misalignment_deg = 0.6;
  t.odometer_scale_error = 0.015;
  t.survey_start_s = 60, t.survey_end_s = 380, t.swing_start_s = 430, t.swing_end_s = 670;
  s.calibration = t;
  return s;
}

}  // namespace

std::vector<Scenario> all_scenarios() {
  using nav::GyroMode;
  std::vector<Scenario> out;
  out.push_back(paper("paper-gc-65n", false, GyroMode::gyrocompass, {241, 248, 3973, 0.58, 1.0, 2.1}));
  out.push_back(paper("paper-gc-pole", true, GyroMode::gyrocompass, {586, 590, 10518, 1.97, 3.7, 10.7}));
  out.push_back(paper("paper-dg-65n", false, GyroMode::directional, {282, 303, 21426, 0.67, 4.5, 2.1}));
  out.push_back(paper("paper-dg-pole", true, GyroMode::directional, {350, 326, 10640, 0.96, 6.4, 10.7}));

  // Today: the same routes with GNSS in windows (1 h in every 6 h, jammed otherwise) and the
  // Transit-type fixes still there, at the 2026 epoch with WMM2025.
  for (const auto& base : {out[0], out[3]}) {
    Scenario s = base;
    s.name = "gnss-windows-" + std::string(base.name == "paper-gc-65n" ? "gc-65n" : "dg-pole");
    s.magnetic_model = "wmm2025";
    s.decimal_year = 2026.5;
    s.gnss = GnssWindows{};
    s.report.reset();
    s.summary = (base.name == "paper-gc-65n" ? std::string("65N 100W NE 10 m/s, gyrocompass")
                                             : std::string("74.7N 95W periodic speed, directional gyro")) +
                ", GNSS 1 h in every 6 h, Transit-type fixes, WMM2025 at 2026.5";
    out.push_back(s);
  }
  {
    // GNSS denied for the whole day, Doppler fixes only: the report's Resolute drive today, where the
    // horizontal field is about 3 400 nT instead of 1985's ~500 nT, so the flux valve helps again.
    Scenario s = out[1];
    s.name = "pole-2026-gc";
    s.magnetic_model = "wmm2025";
    s.decimal_year = 2026.5;
    s.report.reset();
    s.summary = "74.7N 95W periodic speed, gyrocompass, Transit-type fixes only, WMM2025 at 2026.5";
    out.push_back(s);
  }
  {
    // Near today's north dip pole (about 86°N 140°E in 2026), above the gyrocompass limit: DG only,
    // a route with turns on the sea ice, GNSS in windows.
    Scenario s;
    s.name = "pole-2026-dg-route";
    s.lat_deg = 85.5, s.lon_deg = 140.0, s.heading_deg = 0.0;
    s.mode = nav::GyroMode::directional;
    s.magnetic_model = "wmm2025";
    s.decimal_year = 2026.5;
    s.speed_mps = 5.0;
    s.turns = {{3 * 3600.0, 90.0}, {7 * 3600.0, 200.0}, {12 * 3600.0, 300.0}, {18 * 3600.0, 30.0}};
    s.gnss = GnssWindows{8 * 3600.0, 1800.0, 0.0, 30.0};
    s.summary = "85.5N 140E near the 2026 dip pole, directional gyro, 5 m/s with turns, "
                "GNSS 30 min in every 8 h, Transit-type fixes, WMM2025 at 2026.5";
    out.push_back(s);
  }
  {
    // The report's 65°N drive started at 30°N: its Fig. 9 low-latitude fix rate ("about once every 90
    // minutes at low latitudes", §6.3), with the text's gyrocompass (1°/cos lat: 1.15° here).
    Scenario s = paper("transit-30n", false, nav::GyroMode::gyrocompass, {});
    s.lat_deg = 30.0;
    s.gyrocompass_sigma_at_start_deg.reset();
    s.report.reset();
    s.summary = "30N 100W heading NE at 10 m/s, gyrocompass, Transit only, IGRF at 1985.5 (Fig. 9's low latitude)";
    out.push_back(s);
  }
  out.push_back(calibration_session());
  return out;
}

std::optional<Scenario> find_scenario(std::string_view name) {
  for (auto& s : all_scenarios()) {
    if (s.name == name) return s;
  }
  return std::nullopt;
}

SensorModel sensor_model(const Scenario& s) {
  SensorModel m;
  if (s.calibration) {
    const auto& c = *s.calibration;
    m.flux.hard_iron_deg = c.hard_iron_deg;
    m.flux.soft_iron_deg = c.soft_iron_deg;
    m.flux.misalignment_deg = c.flux_misalignment_deg;
    m.gyro.misalignment_sigma_deg = c.gyro_misalignment_deg;
    m.odometer.bias_sigma = c.odometer_scale_error;
    // What a quiet day and a settled gyrocompass leave over a quarter of an hour: 0.005° of
    // gyrocompass error (instead of 1°/cos lat wandering over 12 h), no slowly varying odometer
    // scale (the bias is the whole of it), 10 nT of field variation (0.03° at H = 19 000 nT).
    m.gyro.gc_sigma_equator_deg = 0.005 * std::cos(s.lat_deg * geodesy::deg);
    m.odometer.markov_sigma = 0;
    m.flux.field_variation_nt = 10.0;
  }
  if (s.gyrocompass_sigma_at_start_deg) {
    m.gyro.gc_sigma_equator_deg = *s.gyrocompass_sigma_at_start_deg * std::cos(s.lat_deg * geodesy::deg);
  }
  return m;
}

double speed_at(const Scenario& s, double t_s) {
  if (!s.speed_points.empty()) {
    const auto& p = s.speed_points;
    if (t_s <= p.front().at_s) return p.front().speed_mps;
    for (std::size_t i = 1; i < p.size(); ++i) {
      if (t_s <= p[i].at_s) {
        const double u = (t_s - p[i - 1].at_s) / (p[i].at_s - p[i - 1].at_s);
        return p[i - 1].speed_mps + u * (p[i].speed_mps - p[i - 1].speed_mps);
      }
    }
    return p.back().speed_mps;
  }
  if (s.profile == SpeedProfile::constant) return s.speed_mps;
  constexpr double ramp = 2 * 3600.0, cycle = 8 * 3600.0;
  const double u = std::fmod(std::max(t_s, 0.0), cycle);
  if (u < ramp) return s.speed_mps * u / ramp;
  if (u < 2 * ramp) return s.speed_mps * (2 * ramp - u) / ramp;
  return 0.0;
}

}  // namespace plans::sim
