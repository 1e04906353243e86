// Monte Carlo machinery for the navigator's consistency tests (test_navigator_consistency.cpp) and its
// committed state trace (test_navigator_trace.cpp): a random world drawn from the filter's own error
// model, receivers that answer as real ones would, and the χ² statistics. The method is described at
// the top of test_navigator_consistency.cpp.
#pragma once

#include "filter/navigator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/filter/synthetic_drive.hpp"

namespace plans::nav::mc {

using geodesy::deg;
using geodesy::pi;
using synthetic::Drive;
using synthetic::Gaussian;
using synthetic::RandomErrors;

inline constexpr double kDt = 0.25;
inline constexpr double kDmuMetresPerPulse = 0.0027;  // Lear Siegler DMU: speed quantisation negligible

// ---- statistics -------------------------------------------------------------------------------

inline double chi2_quantile(double dof, double z) {  // Wilson–Hilferty; z the standard-normal quantile
  const double a = 2.0 / (9.0 * dof);
  const double c = 1.0 - a + z * std::sqrt(a);
  return dof * c * c * c;
}

struct Band {
  double lo, hi;
};
// The two-sided 95 % band of the mean of `runs` NEES values of `dof` degrees of freedom each.
inline Band mean_nees_band(int runs, int dof) {
  const double k = static_cast<double>(runs * dof);
  return {chi2_quantile(k, -1.959964) / runs, chi2_quantile(k, 1.959964) / runs};
}

struct Check {
  std::string label;
  double mean;
};
// The checks outside the band, as text; empty when all are inside.
inline std::string outside(const std::vector<Check>& checks, const Band& band) {
  std::ostringstream s;
  for (const auto& c : checks) {
    if (c.mean < band.lo || c.mean > band.hi) s << c.label << ": " << c.mean << " ";
  }
  if (s.str().empty()) return {};
  return s.str() + "(band [" + std::to_string(band.lo) + ", " + std::to_string(band.hi) + "])";
}
inline void print(const char* what, const std::vector<Check>& checks, const Band& band) {
  std::printf("%s, band [%.3f, %.3f]:", what, band.lo, band.hi);
  for (const auto& c : checks) std::printf(" %s %.3f", c.label.c_str(), c.mean);
  std::printf("\n");
}

// ---- errors of the solution -------------------------------------------------------------------

struct Error {
  double north_m, east_m, heading_rad;  // truth − solution
};
inline Error solution_error(const Drive& d) {
  const auto s = d.nav.solution();
  const auto& e = d.config.dr.ellipsoid;
  const double lat = s.position.lat_rad;
  return {(d.truth.lat_rad - lat) * e.meridional_radius_m(lat),
          geodesy::wrap_lon_rad(d.truth.lon_rad - s.position.lon_rad) *
              e.prime_vertical_radius_m(lat) * std::cos(lat),
          std::remainder(d.heading_rad - s.heading_rad, 2 * pi)};
}

struct Nees {
  double position = 0, heading = 0;
};
inline Nees nees(const Drive& d) {
  const Error e = solution_error(d);
  const auto& p = d.nav.ekf().P();
  const Eigen::Matrix2d pp = p.block<2, 2>(kNorth, kNorth);
  const Eigen::Vector2d v{e.north_m, e.east_m};
  return {v.dot(pp.ldlt().solve(v)), e.heading_rad * e.heading_rad / p(kGyroHeading, kGyroHeading)};
}

// ---- the simulated world ----------------------------------------------------------------------

inline geodesy::Position moved(const Drive& d, const geodesy::Position& p, double north_m, double east_m) {
  return geodesy::dr_step(d.config.dr.ellipsoid, p, north_m, east_m, 1.0);
}

// One Monte Carlo run's world: the drive, its random errors and its random numbers. With
// random_height the truth height above the navigator's (constant, supplied) height follows the x1
// model; the Transit fixes depend on it, GNSS and DR do not.
struct World {
  Gaussian n01;
  Drive d;
  RandomErrors errors;
  bool random_height;
  synthetic::GaussMarkov height;

  World(std::uint64_t seed, NavigatorConfig c, GyroMode mode, bool random_truth_height)
      : n01(seed),
        d(c, {65 * deg, -100 * deg, 0}, 2 * pi * n01.uniform(), 10.0, mode),
        errors(d.config, mode, n01),
        random_height(random_truth_height),
        height{d.config.process.map_height.tau_s,
               std::sqrt(d.config.process.map_height.variance) * n01()} {
    const double s0 = d.config.initial_position_sigma_m;
    d.nav = Navigator(d.config, moved(d, d.truth, -s0 * n01(), -s0 * n01()), 0.0, nullptr, nullptr);
    errors.start(d);
    if (random_height) d.truth.height_m = height.x;
  }
  void step() {
    errors.before_step(d, n01);
    if (random_height) d.truth.height_m = height.step(kDt, d.config.process.map_height.variance, n01);
    d.step();
  }
  void gnss(bool position, bool velocity) {
    if (position) {
      const double hdop = 1.0 + 2.0 * n01.uniform();
      const double sigma = hdop * d.config.gnss_sigma_per_hdop_m;
      const auto g = moved(d, d.truth, sigma * n01(), sigma * n01());
      d.nav.on_gnss_position(d.t, g.lat_rad, g.lon_rad, std::nullopt, hdop, hdop);
    }
    if (velocity) {
      const double sv = d.config.gnss_velocity_sigma_mps;
      d.nav.on_gnss_velocity(d.t, d.speed_mps * std::cos(d.heading_rad) + sv * n01(),
                             d.speed_mps * std::sin(d.heading_rad) + sv * n01());
    }
  }
};

// A Transit pass: closest approach now, at the truth, with what the navigator supplies now.
struct Pass {
  double t_s = 0;
  geodesy::Position truth;
  Navigator::Aiding supplied;
  transit::TransitPass pass;
};
inline Pass pass_now(World& w) {
  Pass p{w.d.t, w.d.truth, w.d.nav.aiding(), {}};
  p.pass.fix = w.d.truth;
  for (int attempt = 0; attempt < 20; ++attempt) {
    p.pass.max_elevation_rad = (20.0 + 40.0 * w.n01.uniform()) * deg;
    p.pass.direction =
        w.n01.uniform() < 0.5 ? transit::Direction::northbound : transit::Direction::southbound;
    p.pass.side = w.n01.uniform() < 0.5 ? transit::Side::east : transit::Side::west;
    if (transit::reconstruct_pass(p.pass, w.d.config.transit_model).usable()) return p;
  }
  ADD_FAILURE() << "no usable pass in 20 draws";
  return p;
}
// The receiver told the DR velocity (speed and heading without the filter's x̂5, x̂6): what
// transit_fix() assumes was supplied.
inline Navigator::Aiding dr_velocity(const Drive& d) {
  const auto s = d.nav.solution();
  const auto& x = d.nav.ekf().x();
  const double speed = s.speed_mps / (1.0 + x(kSpeedFactor)), heading = s.heading_rad - x(kGyroHeading);
  return {speed * std::cos(heading), speed * std::sin(heading), d.nav.aiding().height_msl_m};
}
// The receiver's fix for the pass (static error drawn now) and its report to the navigator.
inline void report(World& w, const Pass& p) {
  const auto g = transit::reconstruct_pass(p.pass, w.d.config.transit_model);
  transit::ReceiverTrack track;
  track.height_m = p.truth.height_m;
  track.vn_mps = w.d.speed_mps * std::cos(w.d.heading_rad);
  track.ve_mps = w.d.speed_mps * std::sin(w.d.heading_rad);
  const auto counts = transit::simulate_counts(g, track, 0.0);
  const auto fix = transit::solve_fix(g, counts, p.supplied.height_msl_m, p.supplied.vn_mps,
                                      p.supplied.ve_mps);
  ASSERT_TRUE(fix.converged()) << name(fix.status);
  const double st = w.d.config.transit_static_sigma_m;
  const auto at = moved(w.d, p.truth, fix.north_m + st * w.n01(), fix.east_m + st * w.n01());
  w.d.nav.on_transit_fix(p.t_s, at.lat_rad, at.lon_rad, p.pass.max_elevation_rad, p.pass.direction,
                         p.pass.side);
}

// ---- scenarios --------------------------------------------------------------------------------

struct GnssScenario {
  GyroMode mode = GyroMode::gyrocompass;
  double metres_per_pulse = DeadReckoningConfig{}.metres_per_pulse;
  double duration_s = 3600;
  bool position = true, velocity = false;
  std::vector<double> checkpoints_s;  // NEES after that step's fixes
};
// nees[checkpoint][run]
inline std::vector<std::vector<Nees>> monte_carlo(const GnssScenario& s, int runs, std::uint64_t seed) {
  std::vector<std::vector<Nees>> out(s.checkpoints_s.size());
  NavigatorConfig c;
  c.dr.metres_per_pulse = s.metres_per_pulse;
  for (int r = 0; r < runs; ++r) {
    World w(seed + static_cast<std::uint64_t>(r), c, s.mode, false);
    std::size_t next = 0;
    for (long i = 1; i <= std::lround(s.duration_s / kDt); ++i) {
      w.step();
      if (i % 120 == 0) w.gnss(s.position, s.velocity);
      for (; next < s.checkpoints_s.size() && i == std::lround(s.checkpoints_s[next] / kDt); ++next) {
        out[next].push_back(nees(w.d));
      }
    }
  }
  return out;
}
// The mean over the runs at every checkpoint of one NEES (&Nees::position or &Nees::heading).
inline std::vector<Check> means(const std::vector<double>& t, const std::vector<std::vector<Nees>>& n,
                         double Nees::*which) {
  std::vector<Check> c;
  for (std::size_t i = 0; i < t.size(); ++i) {
    double sum = 0;
    for (const auto& x : n[i]) sum += x.*which;
    c.push_back({"t=" + std::to_string(std::lround(t[i])) + "s", sum / n[i].size()});
  }
  return c;
}

// DG mode, Transit fixes only: closest approach every interval_s, reported report_delay_s later.
struct TransitScenario {
  double metres_per_pulse = DeadReckoningConfig{}.metres_per_pulse;
  int fixes = 4;
  double interval_s = 2700;
  double report_delay_s = 480;
};
struct TransitNees {
  std::vector<Nees> before, after;  // per fix: at the report, before and after it is applied
};
inline TransitNees transit_run(const TransitScenario& s, std::uint64_t seed) {
  NavigatorConfig c;
  c.dr.metres_per_pulse = s.metres_per_pulse;
  World w(seed, c, GyroMode::directional, true);
  TransitNees out;
  std::optional<Pass> pending;
  const long every = std::lround(s.interval_s / kDt), delay = std::lround(s.report_delay_s / kDt);
  for (long i = 1; i <= s.fixes * every + delay; ++i) {
    w.step();
    if (i % every == 0 && i / every <= s.fixes) pending = pass_now(w);
    if (pending && i == std::lround(pending->t_s / kDt) + delay) {
      out.before.push_back(nees(w.d));
      report(w, *pending);
      out.after.push_back(nees(w.d));
      pending.reset();
    }
  }
  EXPECT_EQ(w.d.nav.status().fusion[static_cast<int>(Fusion::transit)].accepted, 2 * s.fixes);
  return out;
}
struct TransitMeans {
  std::vector<Check> position, heading;
};
inline TransitMeans transit_monte_carlo(const TransitScenario& s, int runs, std::uint64_t seed) {
  std::vector<TransitNees> all;
  for (int r = 0; r < runs; ++r) all.push_back(transit_run(s, seed + static_cast<std::uint64_t>(r)));
  TransitMeans m;
  for (int f = 0; f < s.fixes; ++f) {
    double bp = 0, bh = 0, ap = 0, ah = 0;
    for (const auto& r : all) {
      if (static_cast<int>(r.before.size()) <= f) continue;
      bp += r.before[f].position, bh += r.before[f].heading;
      ap += r.after[f].position, ah += r.after[f].heading;
    }
    const std::string n = std::to_string(f + 1);
    m.position.push_back({"before fix " + n, bp / runs});
    m.position.push_back({"after fix " + n, ap / runs});
    m.heading.push_back({"before fix " + n, bh / runs});
    m.heading.push_back({"after fix " + n, ah / runs});
  }
  return m;
}

// ---- the tests --------------------------------------------------------------------------------

}  // namespace plans::nav::mc
