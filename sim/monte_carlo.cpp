#include "sim/monte_carlo.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>

namespace plans::sim {

namespace {
constexpr double kDeg = geodesy::deg;
constexpr double kChi2Two95 = 5.991464547;  // χ²₂ 95 % quantile: the 95 % ellipse
}  // namespace

MonteCarloResult monte_carlo(const Scenario& scenario, const SensorModel& sensors, const Environment& env,
                             const MonteCarloOptions& options) {
  if (options.runs < 1) throw std::invalid_argument("runs must be at least 1, got " + std::to_string(options.runs));
  if (!(options.hours > 0)) throw std::invalid_argument("hours must be positive, got " + std::to_string(options.hours));
  const auto start = std::chrono::steady_clock::now();
  MonteCarloResult out;
  out.runs.resize(static_cast<std::size_t>(options.runs));
  const int threads = std::clamp(options.threads > 0 ? options.threads
                                                     : static_cast<int>(std::thread::hardware_concurrency()),
                                 1, options.runs);
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::atomic<bool> failed{false};
  {
    std::vector<std::jthread> pool;
    for (int w = 0; w < threads; ++w) {
      pool.emplace_back([&] {
        for (int r = next++; r < options.runs && !failed; r = next++) {
          try {
            RunOptions ro;
            ro.hours = options.hours;
            ro.seed = options.seed + static_cast<std::uint64_t>(r);
            out.runs[static_cast<std::size_t>(r)] = simulate(scenario, sensors, env, ro);
          } catch (...) {
            if (!failed.exchange(true)) failure = std::current_exception();
          }
        }
      });
    }
  }
  if (failure) std::rethrow_exception(failure);
  out.summary = summarise(out.runs);
  out.series = series(out.runs);
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

Summary summarise(const std::vector<RunResult>& runs) {
  Summary s;
  double pos = 0, fix = 0, dr = 0, hdg = 0, gyro = 0, flux = 0, nees = 0;
  long n = 0, nfix = 0, inside = 0, intervals = 0;
  double spos = 0, shdg = 0, snees = 0;
  long ns = 0, sinside = 0, larger = 0;
  double interval_sum = 0;
  for (const auto& r : runs) {
    for (const auto& x : r.samples) {
      ++n;
      pos += x.north_m * x.north_m + x.east_m * x.east_m;
      if (x.fix_error_m >= 0) fix += x.fix_error_m * x.fix_error_m, ++nfix;
      dr += x.dr_error_m * x.dr_error_m;
      hdg += x.heading_rad * x.heading_rad;
      gyro += x.gyro_heading_rad * x.gyro_heading_rad;
      flux += x.flux_heading_rad * x.flux_heading_rad;
      const double e = x.nees();
      nees += e;
      if (e <= kChi2Two95) ++inside;
      if (!x.smoothed) continue;
      ++ns;
      spos += x.smoothed_north_m * x.smoothed_north_m + x.smoothed_east_m * x.smoothed_east_m;
      shdg += x.smoothed_heading_rad * x.smoothed_heading_rad;
      const double se = x.smoothed_nees();
      snees += se;
      if (se <= kChi2Two95) ++sinside;
      // A relative margin for rounding: the smoother's variance is the filter's minus a PSD term.
      if (x.sp_nn > x.p_nn * (1 + 1e-9) + 1e-9 || x.sp_ee > x.p_ee * (1 + 1e-9) + 1e-9) ++larger;
    }
    for (std::size_t i = 1; i < r.fix_times_s.size(); ++i) {
      interval_sum += r.fix_times_s[i] - r.fix_times_s[i - 1];
      ++intervals;
    }
  }
  if (n == 0) return s;
  const double dn = static_cast<double>(n);
  s.samples = n;
  s.plans_position_m = std::sqrt(pos / dn);
  s.fix_position_m = nfix ? std::sqrt(fix / static_cast<double>(nfix)) : 0.0;
  s.dr_position_m = std::sqrt(dr / dn);
  s.plans_heading_deg = std::sqrt(hdg / dn) / kDeg;
  s.gyro_heading_deg = std::sqrt(gyro / dn) / kDeg;
  s.flux_heading_deg = std::sqrt(flux / dn) / kDeg;
  s.containment95 = static_cast<double>(inside) / dn;
  s.nees = nees / dn;
  if (ns > 0) {
    const double d = static_cast<double>(ns);
    s.smoothed_samples = ns;
    s.smoothed_position_m = std::sqrt(spos / d);
    s.smoothed_heading_deg = std::sqrt(shdg / d) / kDeg;
    s.smoothed_containment95 = static_cast<double>(sinside) / d;
    s.smoothed_nees = snees / d;
  }
  s.smoothed_larger = larger;
  s.fix_interval_min = intervals ? interval_sum / static_cast<double>(intervals) / 60.0 : 0.0;
  return s;
}

std::vector<SeriesPoint> series(const std::vector<RunResult>& runs) {
  std::vector<SeriesPoint> out;
  if (runs.empty()) return out;
  std::size_t len = runs.front().samples.size();
  for (const auto& r : runs) len = std::min(len, r.samples.size());
  const double k = 1.0 / static_cast<double>(runs.size());
  for (std::size_t i = 0; i < len; ++i) {
    SeriesPoint p;
    p.t_s = runs.front().samples[i].t_s;
    double pos = 0, b = 0, fix = 0, nfix = 0, dr = 0, h = 0, hb = 0, g = 0, f = 0, sp = 0, sh = 0, ns = 0;
    for (const auto& r : runs) {
      const auto& x = r.samples[i];
      pos += x.north_m * x.north_m + x.east_m * x.east_m;
      b += 0.5 * (x.p_nn + x.p_ee);
      if (x.fix_error_m >= 0) fix += x.fix_error_m * x.fix_error_m, ++nfix;
      dr += x.dr_error_m * x.dr_error_m;
      h += x.heading_rad * x.heading_rad;
      hb += x.sigma_heading_rad * x.sigma_heading_rad;
      g += x.gyro_heading_rad * x.gyro_heading_rad;
      f += x.flux_heading_rad * x.flux_heading_rad;
      if (x.smoothed) {
        sp += x.smoothed_north_m * x.smoothed_north_m + x.smoothed_east_m * x.smoothed_east_m;
        sh += x.smoothed_heading_rad * x.smoothed_heading_rad;
        ++ns;
      }
    }
    p.plans_position_m = std::sqrt(pos * k);
    p.position_bound95_m = 2.4477 * std::sqrt(b * k);
    p.fix_position_m = nfix > 0 ? std::sqrt(fix / nfix) : 0.0;
    p.dr_position_m = std::sqrt(dr * k);
    p.plans_heading_deg = std::sqrt(h * k) / kDeg;
    p.heading_bound95_deg = 1.96 * std::sqrt(hb * k) / kDeg;
    p.gyro_heading_deg = std::sqrt(g * k) / kDeg;
    p.flux_heading_deg = std::sqrt(f * k) / kDeg;
    p.smoothed_position_m = ns > 0 ? std::sqrt(sp / ns) : 0.0;
    p.smoothed_heading_deg = ns > 0 ? std::sqrt(sh / ns) / kDeg : 0.0;
    out.push_back(p);
  }
  return out;
}

}  // namespace plans::sim
