// MagneticModel::evaluate per point: WMM2025 (degree 12) and IGRF-14 (degree 13). The models are
// read from $PLANS_DATA_DIR/geomag (or data/geomag under the current directory).
#include "filter/geomag.hpp"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace {

using plans::geomag::MagneticModel;

std::string data_file(const std::string& name) {
  const char* dir = std::getenv("PLANS_DATA_DIR");
  return (dir && *dir ? std::string(dir) + "/" : std::string("data/")) + "geomag/" + name;
}

struct Point {
  double lat_deg, lon_deg, height_km, year;
};

// A fixed spread of points and dates, so that no branch predictor or cache sees one input.
std::vector<Point> points(double from_year, double until_year) {
  std::mt19937_64 rng(20250101);
  std::uniform_real_distribution<double> lat(-90, 90), lon(-180, 180), h(-0.5, 10),
      t(from_year, until_year);
  std::vector<Point> p(4096);
  for (auto& q : p) q = {lat(rng), lon(rng), h(rng), t(rng)};
  return p;
}

template <typename Parse>
void run(benchmark::State& state, const std::string& file, Parse parse) {
  std::ifstream in(data_file(file));
  if (!in) {
    state.SkipWithError(("cannot open " + data_file(file)).c_str());
    return;
  }
  const MagneticModel model = parse(in, file);
  const auto pts = points(model.valid_from_year(), model.valid_until_year());
  std::size_t i = 0;
  for (auto _ : state) {
    const Point& p = pts[i++ & (pts.size() - 1)];
    benchmark::DoNotOptimize(model.evaluate(p.lat_deg, p.lon_deg, p.height_km, p.year));
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["degree"] = model.degree();
}

void BM_EvaluateWmm2025(benchmark::State& state) {
  run(state, "WMM2025.COF", [](std::istream& in, const std::string& name) {
    return MagneticModel::from_wmm_cof(in, name);
  });
}
BENCHMARK(BM_EvaluateWmm2025);

void BM_EvaluateIgrf14(benchmark::State& state) {
  run(state, "igrf14coeffs.txt", [](std::istream& in, const std::string& name) {
    return MagneticModel::from_igrf_table(in, name);
  });
}
BENCHMARK(BM_EvaluateIgrf14);

}  // namespace
