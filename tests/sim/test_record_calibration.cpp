// plans-sim record's calibration session (scenario calibration-drives): the truth file says what the
// sensors in the recording really do. Checked from the recorded frames alone, without the
// calibration code: the flux valve's raw heading + D − the true heading follows the truth file's
// deviation curve, the odometer's pulses over the straight give the truth's scale, and the gyro
// reads the true heading − the truth's misalignment.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "bridges/can/candump_log.hpp"
#include "bridges/can/codec.hpp"
#include "tests/sim/test_record_fixtures.hpp"

namespace plans::sim {
namespace {

namespace fs = std::filesystem;
using geodesy::deg;
using test::TempDir;

struct Frames {
  std::map<long long, double> flux_deg, gyro_deg;  // at whole seconds (µs / 1e6), raw headings
  std::map<long long, std::uint32_t> pulses;
};

Frames read_frames(const fs::path& can_log) {
  Frames f;
  const can::Layout layout;
  for (const auto& l : test::lines_of(can_log)) {
    const auto p = can::parse_candump_line(l);
    if (!p.ok()) continue;
    const auto us = p.record().time.time_since_epoch().count();
    if (us % 1'000'000 != 0) continue;
    const auto d = can::decode(layout, p.record().frame);
    if (!d.ok()) continue;
    const long long s = us / 1'000'000;
    if (const auto* v = std::get_if<can::Fluxvalve>(&d.message())) f.flux_deg[s] = v->heading_deg();
    if (const auto* g = std::get_if<can::Gyro>(&d.message())) f.gyro_deg[s] = g->heading_deg;
    if (const auto* o = std::get_if<can::Odometer>(&d.message())) f.pulses[s] = o->pulse_count;
  }
  return f;
}

TEST(RecordCalibration, TheTruthFileDescribesTheRecordedSensors) {
  TempDir dir("calibration");
  test::record("calibration-drives", 0.2, 3, dir.path);
  const auto truth = nlohmann::json::parse(test::slurp(dir.path / "calibration_truth.json"));
  const auto rows = test::read_truth(dir.path / "truth.csv");
  const auto frames = read_frames(dir.path / "can.log");
  const auto epoch = truth["session_epoch_unix_s"].get<long long>();
  EXPECT_EQ(epoch, session_epoch(2026.5).time_since_epoch().count());
  EXPECT_EQ(truth["scenario"], "calibration-drives");

  // The straight: pulses × nominal scale = true distance × (1 + e).
  const auto& odo = truth["odometer"];
  const double e = odo["scale_error"].get<double>();
  EXPECT_DOUBLE_EQ(e, 0.015);
  const long long s0 = epoch + 60, s1 = epoch + 380;
  const double true_m = test::distance_m(rows.at(s0).lat_deg, rows.at(s0).lon_deg, rows.at(s1).lat_deg, rows.at(s1).lon_deg);
  EXPECT_NEAR(true_m, 1550.0, 5.0);
  const double odo_m = (frames.pulses.at(s1) - frames.pulses.at(s0)) * odo["nominal_metres_per_pulse"].get<double>();
  EXPECT_NEAR(odo_m / true_m - 1.0, e, 0.0005);
  EXPECT_NEAR(odo["true_metres_per_pulse"].get<double>(), 0.2094 / 1.015, 1e-9);

  // The gyro: true − gyro heading = μ (within its 0.01° resolution and 0.005° of Markov error).
  const double mu = truth["gyro_misalignment_deg"].get<double>();
  for (long long s = epoch + 100; s < epoch + 700; s += 37) {
    EXPECT_NEAR(std::remainder(rows.at(s).heading_deg - frames.gyro_deg.at(s), 360.0), mu, 0.03) << s - epoch;
  }

  // The flux valve over the circles: raw + D − true follows the truth's curve, to its noise
  // (0.4° white at H ≈ 19 000 nT): the mean difference over the circles is within 0.1°.
  const auto& d = truth["deviation_deg"];
  const double decl = d["site_declination_deg"].get<double>();
  double sum = 0, sum2 = 0;
  int n = 0;
  for (long long s = epoch + 431; s <= epoch + 670; ++s) {
    const double th = rows.at(s).heading_deg * deg;
    const double curve = d["c0"].get<double>() + d["a1"].get<double>() * std::sin(th) + d["b1"].get<double>() * std::cos(th) +
                         d["a2"].get<double>() * std::sin(2 * th) + d["b2"].get<double>() * std::cos(2 * th);
    const double measured = std::remainder(frames.flux_deg.at(s) + decl - rows.at(s).heading_deg, 360.0);
    const double diff = measured - curve;
    sum += diff, sum2 += diff * diff, ++n;
  }
  EXPECT_EQ(n, 240);
  EXPECT_NEAR(sum / n, 0.0, 0.1);
  EXPECT_LT(std::sqrt(sum2 / n), 0.6);  // without the curve the flux error would be ~3.5° RMS
  EXPECT_EQ(truth["swing"]["start_s"], 430.0);
  EXPECT_EQ(truth["survey"]["end_utc"], "2026-07-02T00:06:20.000Z");
}

TEST(RecordCalibration, OtherScenariosWriteNoTruthFile) {
  TempDir dir("no-calibration");
  test::record("paper-gc-65n", 0.01, 1, dir.path);
  EXPECT_FALSE(fs::exists(dir.path / "calibration_truth.json"));
  const auto s = *find_scenario("paper-gc-65n");
  EXPECT_THROW(calibration_truth_json(s, sensor_model(s), Environment::load(s)), std::invalid_argument);
}

}  // namespace
}  // namespace plans::sim
