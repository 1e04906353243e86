// The elevation map and the geoid per point (ETOPO5 15' and EGM96 15' from $PLANS_DATA_DIR/dem), and
// the time to load the default elevation map.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "geodata/geodata.hpp"

namespace {

namespace geodata = plans::geodata;

struct Point {
  double lat_deg, lon_deg;
};

// A fixed spread over the globe, so that no cache line or branch predictor sees one input.
std::vector<Point> points() {
  std::mt19937_64 rng(20250101);
  std::uniform_real_distribution<double> lat(-90, 90), lon(-180, 180);
  std::vector<Point> p(4096);
  for (auto& q : p) q = {lat(rng), lon(rng)};
  return p;
}

// Loads through the product's loaders, or skips the benchmark saying why.
template <typename Load>
auto load_or_skip(benchmark::State& state, Load load) -> std::optional<decltype(load())> {
  const char* dir = std::getenv("PLANS_DATA_DIR");
  if (!dir || !*dir) {
    state.SkipWithError("PLANS_DATA_DIR is not set (run through `cmake --build <dir> --target bench`)");
    return std::nullopt;
  }
  try {
    return load();
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return std::nullopt;
  }
}

void BM_ElevationMapHeight(benchmark::State& state) {
  const auto map = load_or_skip(state, [] { return geodata::load_default_elevation_map(); });
  if (!map) return;
  const auto pts = points();
  std::size_t i = 0;
  for (auto _ : state) {
    const Point& p = pts[i++ & (pts.size() - 1)];
    benchmark::DoNotOptimize(map->height(p.lat_deg, p.lon_deg));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ElevationMapHeight);

void BM_GeoidUndulation(benchmark::State& state) {
  const auto geoid = load_or_skip(state, [] { return geodata::load_default_geoid(); });
  if (!geoid) return;
  const auto pts = points();
  std::size_t i = 0;
  for (auto _ : state) {
    const Point& p = pts[i++ & (pts.size() - 1)];
    benchmark::DoNotOptimize(geoid->undulation_m(p.lat_deg, p.lon_deg));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_GeoidUndulation);

// Startup cost: parsing the 5.4 MB ESRI ASCII grid through GDAL.
void BM_LoadDefaultElevationMap(benchmark::State& state) {
  if (!load_or_skip(state, [] { return geodata::data_file("dem/etopo5_15min.asc"); })) return;
  for (auto _ : state) {
    auto map = geodata::load_default_elevation_map();
    benchmark::DoNotOptimize(map);
  }
}
BENCHMARK(BM_LoadDefaultElevationMap)->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace
