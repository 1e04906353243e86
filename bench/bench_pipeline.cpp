// Whole-pipeline figures (timed runs, not micro-benchmarks):
//  - Monte Carlo: one 20 × 24 h run of each of the report's scenarios (issue: simulator), wall time
//    and simulated seconds per wall second;
//  - replay: a 24 h session recorded by plans-sim, run through the CAN and NMEA decoders, the bus
//    reorder stage and the filter as plansd --replay does, in simulated seconds per wall second.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <unistd.h>

#include "daemon/core/replay.hpp"
#include "sim/monte_carlo.hpp"
#include "sim/record.hpp"

namespace {

using namespace plans;

void MonteCarlo20x24h(benchmark::State& state, const char* scenario) {
  const auto s = *sim::find_scenario(scenario);
  const auto env = sim::Environment::load(s);
  sim::MonteCarloOptions o;  // 20 runs × 24 h, every core
  double wall = 0;
  for (auto _ : state) {
    const auto r = sim::monte_carlo(s, sim::sensor_model(s), env, o);
    wall = r.wall_s;
    benchmark::DoNotOptimize(r.summary.plans_position_m);
  }
  state.counters["wall_s"] = wall;
  state.counters["sim_s_per_wall_s"] = 20 * 24 * 3600.0 / wall;
}
BENCHMARK_CAPTURE(MonteCarlo20x24h, paper_gc_65n, "paper-gc-65n")->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(MonteCarlo20x24h, paper_gc_pole, "paper-gc-pole")->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(MonteCarlo20x24h, paper_dg_65n, "paper-dg-65n")->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK_CAPTURE(MonteCarlo20x24h, paper_dg_pole, "paper-dg-pole")->Unit(benchmark::kSecond)->Iterations(1);

void Replay24hSession(benchmark::State& state) {
  const auto dir = std::filesystem::temp_directory_path() / ("plans-bench-replay-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const auto s = *sim::find_scenario("gnss-windows-gc-65n");
  const auto env = sim::Environment::load(s);
  const auto recorded = sim::record_session(s, sim::sensor_model(s), env, {dir, 24.0, 1});
  daemon::ReplayOptions o;
  o.dir = dir;
  o.core.start = geodesy::Position{s.lat_deg * geodesy::deg, s.lon_deg * geodesy::deg, 0};
  o.model = &env.model;
  o.map = &env.map;
  long points = 0;
  o.on_track = [&](const daemon::TrackPoint&) { ++points; };
  daemon::ReplayResult r;
  for (auto _ : state) r = daemon::replay(o);
  state.counters["session_s"] = r.session_s;
  state.counters["wall_s"] = r.wall_s;
  state.counters["x_real_time"] = r.session_s / r.wall_s;
  state.counters["frames"] = static_cast<double>(r.can_lines);
  state.counters["sentences"] = static_cast<double>(r.nmea_lines);
  state.counters["MB"] = static_cast<double>(recorded.counts.bytes) / 1e6;
  std::filesystem::remove_all(dir);
}
BENCHMARK(Replay24hSession)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
