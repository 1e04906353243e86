// The filter's per-step costs: one predict (PHI and Q of eq. 25-29), one scalar update of each
// measurement type (Joseph form), the same update in the short "standard" form for comparison, and
// building a Transit fix's rows from its sensitivity.
#include <benchmark/benchmark.h>

#include <cmath>

#include "filter/ekf.hpp"
#include "filter/measurements.hpp"
#include "filter/transit.hpp"

namespace {

using namespace plans::nav;
constexpr double kDeg = M_PI / 180.0;

StateMatrix initial_p() {
  StateVector sd;
  sd << 50, 100, 0.05, 5e-6, 0.03, 0.01, 200, 200;
  return sd.cwiseAbs2().asDiagonal();
}

void BM_Predict(benchmark::State& state) {
  ErrorStateEkf f(GyroMode::directional, StateVector::Zero(), initial_p());
  const ProcessModel m;
  double th = 0.3;
  for (auto _ : state) {
    f.predict(0.25, {10.0, th}, m);
    th += 1e-4;
    benchmark::DoNotOptimize(f.P().data());
  }
}
BENCHMARK(BM_Predict);

// Each iteration applies one measurement to a fresh copy of the same filter, so the cost does not
// depend on P shrinking; the copy is measured separately and is small (8×8 doubles).
template <typename Make>
void run_update(benchmark::State& state, Make make) {
  const ErrorStateEkf base(GyroMode::directional, StateVector::Zero(), initial_p());
  const ScalarMeasurement m = make();
  for (auto _ : state) {
    ErrorStateEkf f = base;
    benchmark::DoNotOptimize(f.update(m.z, m.h, m.r, 5.0));
    benchmark::DoNotOptimize(f.P().data());
  }
}

void BM_CopyOnly(benchmark::State& state) {
  const ErrorStateEkf base(GyroMode::directional, StateVector::Zero(), initial_p());
  for (auto _ : state) {
    ErrorStateEkf f = base;
    benchmark::DoNotOptimize(f.P().data());
  }
}
BENCHMARK(BM_CopyOnly);

void BM_UpdateMapMinusBaro(benchmark::State& s) { run_update(s, [] { return map_minus_baro(400, 380, 15); }); }
void BM_UpdateMapMinusGnss(benchmark::State& s) { run_update(s, [] { return map_minus_gnss_height(400, 410, 1.5, 10, 15); }); }
void BM_UpdateMagnetic(benchmark::State& s) { run_update(s, [] { return magnetic_minus_gyro(0.02, 1e-3); }); }
void BM_UpdateDrift(benchmark::State& s) { run_update(s, [] { return stationary_drift(0.1, 0.1001, 60, 1e-6); }); }
void BM_UpdateGnssPosition(benchmark::State& s) { run_update(s, [] { return gnss_position(30, -20, 10, 10).north; }); }
void BM_UpdateGnssVelocity(benchmark::State& s) { run_update(s, [] { return gnss_velocity(7.2, 7.0, 10, 0.8, 0.1).north; }); }
void BM_UpdateTransit(benchmark::State& s) {
  run_update(s, [] {
    const plans::transit::TransitRows rows{0.48, 1.39, -250, 220, -860, 245};
    return transit_fix(120, -300, rows, 10, 0.8, 50).north;
  });
}
BENCHMARK(BM_UpdateMapMinusBaro);
BENCHMARK(BM_UpdateMapMinusGnss);
BENCHMARK(BM_UpdateMagnetic);
BENCHMARK(BM_UpdateDrift);
BENCHMARK(BM_UpdateGnssPosition);
BENCHMARK(BM_UpdateGnssVelocity);
BENCHMARK(BM_UpdateTransit);

// The same update as BM_UpdateTransit in the short form P ← (I − K·H)·P, for the Joseph-form cost
// comparison (docs: the filter uses Joseph).
void BM_UpdateTransitStandardForm(benchmark::State& state) {
  const plans::transit::TransitRows rows{0.48, 1.39, -250, 220, -860, 245};
  const auto m = transit_fix(120, -300, rows, 10, 0.8, 50).north;
  const StateMatrix p0 = initial_p();
  for (auto _ : state) {
    StateMatrix p = p0;
    const StateVector ph = p * m.h.transpose();
    const StateVector k = ph / (m.h.dot(ph) + m.r);
    p = (StateMatrix::Identity() - k * m.h) * p;
    benchmark::DoNotOptimize(p.data());
  }
}
BENCHMARK(BM_UpdateTransitStandardForm);

void BM_TransitRowsFromPass(benchmark::State& state) {
  plans::transit::TransitPass pass;
  pass.fix = {65 * kDeg, -100 * kDeg, 300.0};
  double alpha = 20;
  for (auto _ : state) {
    pass.max_elevation_rad = alpha * kDeg;
    alpha = alpha < 70 ? alpha + 0.37 : 20;
    const auto s = plans::transit::sensitivity(pass, {}, {7.1, 7.1, 0.0});
    benchmark::DoNotOptimize(plans::transit::filter_rows(s));
  }
}
BENCHMARK(BM_TransitRowsFromPass)->Unit(benchmark::kMicrosecond);

}  // namespace
