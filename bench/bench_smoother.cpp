// The fixed-interval smoother (filter/smoother.hpp) on a day's record: a 24 h closed-loop drive
// through the real LateFixNavigator (odometer and gyro at 4 Hz, GNSS once a second for one hour in
// every six, a Transit-type fix every 40 min reported 10 min late and fused by replay), recorded at
// plansd's 1 s interval. Measured: the RTS pass alone, and what `plansctl smooth` does with a stored
// day (read the record from SQLite, smooth, write the smoothed track), with the record's size on
// disk per 24 h as a counter (issue 11: ≤ 100 MB per 24 h, ≤ 10 s to smooth 24 h).
#include <benchmark/benchmark.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/scratch_dir.hpp"
#include "filter/late_fix.hpp"
#include "filter/smoother.hpp"
#include "sim/random.hpp"
#include "storage/reader.hpp"
#include "storage/row_io.hpp"
#include "storage/schema.hpp"
#include "storage/smoothed_track.hpp"

namespace {

using namespace plans;
using geodesy::deg;
namespace fs = std::filesystem;

constexpr double kDt = 0.25;
constexpr double kHours = 24;

std::vector<nav::SmootherStep> day_record() {
  nav::NavigatorConfig config;  // smoother_interval_s = 1, as plansd
  geodesy::Position truth{65 * deg, -100 * deg, 0};
  nav::LateFixNavigator navigator(config, truth, 0.0, nullptr, nullptr);
  sim::Gaussian n01{3};
  sim::GaussMarkov gyro{3600.0, 0.5 * deg};
  double carry = 0;
  std::uint32_t pulses = 0;
  std::uint16_t ms = 0;
  struct Pending {
    double tca_s, report_s;
    geodesy::Position fix;
  };
  std::vector<Pending> pending;
  std::vector<nav::SmootherStep> steps;
  const long n = std::lround(kHours * 3600 / kDt);
  for (long i = 1; i <= n; ++i) {
    const double t = static_cast<double>(i) * kDt;
    const double heading = 45 * deg + 20 * deg * std::sin(t / 1800);
    const double speed = 10.0;
    truth = geodesy::dr_step(config.dr.ellipsoid, truth, speed * std::cos(heading), speed * std::sin(heading), kDt);
    carry += speed * kDt * 1.01 / config.dr.metres_per_pulse;
    const auto whole = static_cast<std::uint32_t>(carry);
    carry -= whole;
    pulses += whole;
    ms = static_cast<std::uint16_t>(ms + 250);
    navigator.on_gyro(t, heading - gyro.step(kDt, std::pow(0.5 * deg, 2), n01), nav::GyroMode::gyrocompass);
    navigator.on_odometer(t, {pulses, ms});
    if (i % 4 == 0 && std::fmod(t, 6 * 3600.0) < 3600.0) {
      const auto at = geodesy::dr_step(config.dr.ellipsoid, truth, 5 * n01(), 5 * n01(), 1.0);
      navigator.on_gnss_position(t, at.lat_rad, at.lon_rad, std::nullopt, 1.0, 1.5);
    }
    if (i % std::lround(2400 / kDt) == 0) {
      pending.push_back({t, t + 600, geodesy::dr_step(config.dr.ellipsoid, truth, 50 * n01(), 50 * n01(), 1.0)});
    }
    while (!pending.empty() && pending.front().report_s <= t) {
      const auto& p = pending.front();
      navigator.on_transit_fix(p.tca_s, p.fix.lat_rad, p.fix.lon_rad, 35 * deg, transit::Direction::northbound,
                               transit::Side::east);
      pending.erase(pending.begin());
    }
    if (i % 4000 == 0) {
      auto s = navigator.take_steps();
      steps.insert(steps.end(), s.begin(), s.end());
    }
  }
  navigator.close_step();
  auto s = navigator.take_steps();
  steps.insert(steps.end(), s.begin(), s.end());
  return steps;
}

const std::vector<nav::SmootherStep>& record() {
  static const std::vector<nav::SmootherStep> r = day_record();
  return r;
}

void BM_SmoothDayInMemory(benchmark::State& state) {
  const auto& steps = record();
  std::size_t epochs = 0;
  for (auto _ : state) {
    epochs = 0;
    for (const auto& chain : nav::chains(steps)) {
      const auto smoothed = nav::smooth(chain);
      for (std::size_t k = 0; k < chain.size(); ++k) {
        benchmark::DoNotOptimize(nav::smoothed_solution(chain[k].solution, smoothed[k]));
      }
      epochs += smoothed.size();
    }
  }
  state.counters["stored_intervals"] = static_cast<double>(steps.size());
  state.counters["epochs"] = static_cast<double>(epochs);
}
BENCHMARK(BM_SmoothDayInMemory)->Unit(benchmark::kSecond)->Iterations(3);

using plans::bench::ScratchDir;

// What plansctl smooth does with a stored day, less the CSV.
void BM_SmoothStoredDay(benchmark::State& state) {
  const auto& steps = record();
  ScratchDir dir;
  const auto path = dir / "plans.db";
  const storage::UtcTime t0(std::chrono::seconds(1782950400));  // 2026-07-02T00:00:00Z
  auto utc = [&](double t_s) { return t0 + std::chrono::microseconds(std::llround(t_s * 1e6)); };
  std::uintmax_t empty_bytes = 0;
  {
    storage::OpenResult r = storage::open_or_create(path);
    r.db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
    empty_bytes = fs::file_size(path);
    storage::RowInserter in(r.db);
    storage::Transaction tx(r.db);
    for (const auto& s : steps) in.insert(storage::SmootherStepRow{utc(s.t_s), s, "ok"});
    tx.commit();
    r.db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
  }
  const double record_bytes = static_cast<double>(fs::file_size(path) - empty_bytes);
  std::size_t points = 0;
  for (auto _ : state) {
    const storage::Reader reader(path);
    std::vector<nav::SmootherStep> all;
    std::vector<storage::UtcTime> times;
    reader.each_smoother_step(std::nullopt, std::nullopt, [&](storage::SmootherStepRow&& r) {
      all.push_back(r.step);
      times.push_back(*r.time);
    });
    std::vector<storage::TrackRow> rows;
    for (const auto& indices : nav::chain_indices(all)) {
      const auto smoothed = nav::smooth(all, indices);
      for (std::size_t k = 0; k < indices.size(); ++k) {
        const auto s = nav::smoothed_solution(all[indices[k]].solution, smoothed[k]);
        storage::TrackRow row;
        row.time = times[indices[k]];
        if (!rows.empty() && rows.back().time >= row.time) continue;
        row.lat_deg = s.lat_rad / deg, row.lon_deg = s.lon_rad / deg, row.heading_deg = s.heading_rad / deg;
        row.gyro_mode = "gyrocompass", row.status = "ok";
        rows.push_back(row);
      }
    }
    storage::replace_smoothed_track(path, rows);
    points = rows.size();
  }
  state.counters["record_MB_per_24h"] = record_bytes / 1e6 * 24 / kHours;
  state.counters["stored_intervals"] = static_cast<double>(steps.size());
  state.counters["smoothed_points"] = static_cast<double>(points);
}
BENCHMARK(BM_SmoothStoredDay)->Unit(benchmark::kSecond)->Iterations(3);

}  // namespace
