// One DR integration step and one UTM conversion, the per-sample work of the 4 Hz DR loop and of
// every position the API answers.
#include <benchmark/benchmark.h>

#include <GeographicLib/UTMUPS.hpp>

#include <array>
#include <cmath>

#include "filter/atmosphere.hpp"
#include "filter/geodesy.hpp"
#include "filter/gridref.hpp"

namespace {

using plans::geodesy::deg;

void BM_DrStep(benchmark::State& state) {
  const auto ell = plans::geodesy::Ellipsoid::wgs84();
  plans::geodesy::Position p{65 * deg, -100 * deg, 200.0};
  double heading = 0.8;
  for (auto _ : state) {
    p = plans::geodesy::dr_step(ell, p, 10 * std::cos(heading), 10 * std::sin(heading), 0.25, 0.02);
    heading += 1e-3;
    benchmark::DoNotOptimize(p);
  }
  state.counters["lat_deg"] = p.lat_rad / deg;
}
BENCHMARK(BM_DrStep);

void BM_DrStepNearPole(benchmark::State& state) {
  const auto ell = plans::geodesy::Ellipsoid::wgs84();
  plans::geodesy::Position p{89.95 * deg, 0.0, 0.0};
  for (auto _ : state) {
    p = plans::geodesy::dr_step(ell, p, 0.0, 10.0, 0.25);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_DrStepNearPole);

// Points across UTM zones and both UPS caps, so no branch is always predicted.
constexpr std::array<std::array<double, 2>, 8> kPoints{{
    {65.0, -100.0}, {75.0, -99.0}, {45.42, -75.70}, {-33.9, 151.2},
    {60.0, 5.0}, {78.0, 15.0}, {86.0, 40.0}, {-85.0, -120.0}}};

void BM_UtmUpsForward(benchmark::State& state) {
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& pt = kPoints[i++ % kPoints.size()];
    int zone = 0;
    bool north = true;
    double x = 0, y = 0;
    GeographicLib::UTMUPS::Forward(pt[0], pt[1], zone, north, x, y);
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(y);
  }
}
BENCHMARK(BM_UtmUpsForward);

void BM_ToGridWithMgrs(benchmark::State& state) {
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& pt = kPoints[i++ % kPoints.size()];
    benchmark::DoNotOptimize(plans::gridref::to_grid(pt[0], pt[1]));
  }
}
BENCHMARK(BM_ToGridWithMgrs);

void BM_BaroHeight(benchmark::State& state) {
  const auto atm = plans::atmosphere::StandardAtmosphere::icao();
  double p = 90000;
  for (auto _ : state) {
    benchmark::DoNotOptimize(atm.height_m(p));
    p = p < 100000 ? p + 1.0 : 90000;
  }
}
BENCHMARK(BM_BaroHeight);

}  // namespace
