// Simulation scenarios: where the vehicle starts, how it drives, which gyro mode, which epoch and
// which aids it has. The four "paper-" scenarios are the report's §7 (digest §9) with its table.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "filter/nav_state.hpp"

namespace plans::sim {

enum class SpeedProfile {
  constant,  // speed_mps throughout
  periodic,  // the report's "near the pole" profile: 0 → speed_mps over 2 h, back to 0 over 2 h,
             // stationary 4 h, repeated (an 8 h cycle)
};

// From at_s on, the vehicle steers towards heading_deg (true, +cw from north) at the scenario's turn
// rate. Before the first turn it holds the start heading (a rhumb line).
struct Turn {
  double at_s = 0;
  double heading_deg = 0;
};

// A speed profile as points (time s, speed m/s), straight lines between them, the last speed held after
// the last point; used instead of `profile` when not empty.
struct SpeedPoint {
  double at_s = 0;
  double speed_mps = 0;
};

// A calibration session's sensor errors, set instead of drawn, so that a test can compare what the
// calibration drives recover with the truth (written to DIR/calibration_truth.json by `record`).
// With it sensor_model() switches the slowly varying errors the calibrations cannot tell from the
// constant ones (the gyrocompass's Markov error, the odometer's Markov scale, the field's hourly
// variation) down to what a quiet day leaves: the truth is then the constants below.
struct CalibrationTruth {
  // Flux valve, report §3.2 (m3, m2, m4): raw magnetic heading = θm + hard·sin(θm + hard_phase)
  // + soft·sin(2θm + soft_phase) + misalignment + noise, θm the true magnetic heading (true − D).
  double hard_iron_deg = 0, hard_iron_phase_deg = 0;
  double soft_iron_deg = 0, soft_iron_phase_deg = 0;
  double flux_misalignment_deg = 0;
  double gyro_misalignment_deg = 0;  // μ = true − gyro heading, +cw (report §3.1.1 t1)
  double odometer_scale_error = 0;   // e: the odometer reads true distance × (1 + e)
  // When the drive's parts happen, s since the start: the vehicle stands at the first surveyed
  // point until survey_start_s and at the second from survey_end_s until swing_start_s; it circles
  // from swing_start_s to swing_end_s.
  double survey_start_s = 0, survey_end_s = 0, swing_start_s = 0, swing_end_s = 0;
};

// GNSS is available during [start_s + k·period_s, start_s + k·period_s + available_s); outside it
// is jammed. A fix every interval_s while available.
struct GnssWindows {
  double period_s = 6 * 3600.0;
  double available_s = 3600.0;
  double start_s = 0;
  double interval_s = 30.0;
};

// The report's table row (digest §9): RMS over 20 runs and 24 h.
struct ReportFigures {
  double plans_position_m, fix_position_m, dr_position_m;
  double plans_heading_deg, gyro_heading_deg, flux_heading_deg;
};

struct Scenario {
  std::string name;
  std::string summary;
  double lat_deg = 65.0, lon_deg = -100.0;  // start, geodetic WGS84
  double heading_deg = 45.0;                // start heading, true
  SpeedProfile profile = SpeedProfile::constant;
  double speed_mps = 10.0;
  std::vector<Turn> turns;
  double turn_rate_deg_per_s = 3.0;
  nav::GyroMode mode = nav::GyroMode::gyrocompass;
  // The gyrocompass's 1σ heading error at the start latitude, if not the text's 1°/cos(lat); it
  // still grows as 1/cos(lat) from there (sensor_model(): the report's table at 65°N).
  std::optional<double> gyrocompass_sigma_at_start_deg;
  std::string magnetic_model = "igrf14";  // "igrf14", "wmm2025" or "wmm2020"
  double decimal_year = 1985.5;
  bool transit = true;                    // a Transit-type constellation
  std::optional<GnssWindows> gnss;
  double metres_per_pulse = 0.2094;       // odometer pickoff: Masstech TRIO (report §3.1)
  std::optional<ReportFigures> report;    // the report's results, for the paper scenarios
  std::vector<SpeedPoint> speed_points;   // when not empty, instead of profile/speed_mps
  std::optional<CalibrationTruth> calibration;  // a calibration session: errors set, not drawn
};

// Every scenario plans-sim knows, the report's four first.
std::vector<Scenario> all_scenarios();
// The scenario of that name, or nullopt.
std::optional<Scenario> find_scenario(std::string_view name);

// The sensors of the scenario: SensorModel's defaults with the scenario's gyrocompass.
struct SensorModel;
SensorModel sensor_model(const Scenario& s);

// True speed at t_s (≥ 0), m/s.
double speed_at(const Scenario& s, double t_s);

}  // namespace plans::sim
