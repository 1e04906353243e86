// One Transit-fix sensitivity evaluation (pass reconstruction + simulated counts + Gauss–Newton
// solve
// + implicit derivative), the work the filter does once per fix; and the parts on their own.
#include <benchmark/benchmark.h>

#include <array>

#include "filter/transit.hpp"

namespace {

using plans::geodesy::deg;
using namespace plans::transit;

constexpr std::array<double, 7> kAlphaDeg{12.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0};

TransitPass pass(std::size_t i) {
  const auto dir = (i / kAlphaDeg.size()) % 2 ? Direction::southbound : Direction::northbound;
  const auto side = (i / (2 * kAlphaDeg.size())) % 2 ? Side::west : Side::east;
  return {{65 * deg, -100 * deg, 200.0}, kAlphaDeg[i % kAlphaDeg.size()] * deg, dir, side};
}

void BM_Sensitivity(benchmark::State& state) {
  const TransitModel model;
  std::size_t i = 0, ok = 0;
  for (auto _ : state) {
    const auto s = sensitivity(pass(i++), model, {3.0, 4.0, 10.0});
    ok += s.ok();
    benchmark::DoNotOptimize(s);
  }
  state.counters["ok_fraction"] = static_cast<double>(ok) / static_cast<double>(i);
}
BENCHMARK(BM_Sensitivity);

void BM_SensitivityByDifferences(benchmark::State& state) {
  const TransitModel model;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto s = sensitivity_by_differences(reconstruct_pass(pass(i++), model), {3.0, 4.0, 10.0});
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_SensitivityByDifferences);

void BM_ReconstructPass(benchmark::State& state) {
  const TransitModel model;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto g = reconstruct_pass(pass(i++), model);
    benchmark::DoNotOptimize(g);
  }
}
BENCHMARK(BM_ReconstructPass);

// A fix from counts, started 3 km away (the receiver's own work per pass).
void BM_SolveFix(benchmark::State& state) {
  const auto g = reconstruct_pass(pass(3));
  const auto counts = simulate_counts(g, {0.0, 0.0, 200.0, 3.0, 4.0}, 10.0);
  SolverOptions opt;
  opt.start_north_m = 3000.0;
  opt.start_east_m = -2000.0;
  for (auto _ : state) {
    const auto sol = solve_fix(g, counts, 200.0, 3.0, 4.0, opt);
    benchmark::DoNotOptimize(sol);
  }
}
BENCHMARK(BM_SolveFix);

}  // namespace
