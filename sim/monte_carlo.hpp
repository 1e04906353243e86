// Monte Carlo over seeded runs of one scenario (report §7: 20 runs × 24 h, the RMS over runs and
// time), and the time series of the report's figures 17–24 (RMS over the runs at each sample time).
#pragma once

#include <cstdint>
#include <vector>

#include "sim/simulation.hpp"

namespace plans::sim {

struct MonteCarloOptions {
  int runs = 20;
  double hours = 24.0;
  std::uint64_t seed = 1;  // run r uses seed + r
  int threads = 0;         // 0: one per core
};

// RMS over every run and every sample (the report's table), in the contract's units.
struct Summary {
  double plans_position_m = 0, fix_position_m = 0, dr_position_m = 0;
  double plans_heading_deg = 0, gyro_heading_deg = 0, flux_heading_deg = 0;
  double containment95 = 0;  // fraction of samples with the truth inside the filter's 95 % ellipse
  double nees = 0;           // mean position NEES (2 degrees of freedom: 2 is consistent)
  double fix_interval_min = 0;  // mean minutes between reported Transit-type fixes
  long samples = 0;
  // The fixed-interval smoother over each whole run (filter/smoother.hpp), at the same samples.
  double smoothed_position_m = 0, smoothed_heading_deg = 0;
  double smoothed_containment95 = 0, smoothed_nees = 0;
  long smoothed_samples = 0;
  // Samples where the smoothed position variance (either axis) exceeds the filter's: 0 expected.
  long smoothed_larger = 0;
};

// At each sample time: RMS over the runs of the errors, and the filter's 95 % bounds (the RMS over
// runs of 2.448·σ for position — the radius of a circle holding 95 % for a circular error — and
// 1.96·σ for heading).
struct SeriesPoint {
  double t_s = 0;
  double plans_position_m = 0, position_bound95_m = 0;
  double fix_position_m = 0, dr_position_m = 0;
  double plans_heading_deg = 0, heading_bound95_deg = 0;
  double gyro_heading_deg = 0, flux_heading_deg = 0;
  double smoothed_position_m = 0, smoothed_heading_deg = 0;
};

struct MonteCarloResult {
  std::vector<RunResult> runs;
  Summary summary;
  std::vector<SeriesPoint> series;
  double wall_s = 0;
};

MonteCarloResult monte_carlo(const Scenario& scenario, const SensorModel& sensors, const Environment& env,
                             const MonteCarloOptions& options);

Summary summarise(const std::vector<RunResult>& runs);
std::vector<SeriesPoint> series(const std::vector<RunResult>& runs);

}  // namespace plans::sim
