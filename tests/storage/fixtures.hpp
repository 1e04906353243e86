// Shared by the storage tests: a temporary directory removed afterwards, rows with recognisable
// contents, and whole-file reads to prove a file was not touched.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <cstdio>
#include <string>
#include <system_error>

#include "storage/rows.hpp"

namespace plans::storage::test {

class TempDir {
 public:
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string pattern = std::string(base != nullptr && *base != '\0' ? base : "/tmp") + "/plans-storage-XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + pattern);
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline std::string read_file(const std::filesystem::path& p) {
  // stdio: GCC 12 sees a null dereference in istreambuf_iterator that is not there.
  std::string out;
  if (std::FILE* f = std::fopen(p.c_str(), "rb")) {
    char buf[65536];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
    std::fclose(f);
  }
  return out;
}

inline void write_file(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
}

inline UtcTime utc_s(double seconds_since_2026) {
  // 2026-01-01T00:00:00Z = 1767225600 s
  return UtcTime(std::chrono::microseconds(1767225600LL * 1000000LL +
                                           std::llround(seconds_since_2026 * 1e6)));
}

// A track row whose every field tells its index apart.
inline TrackRow track_row(int i, UtcTime t) {
  TrackRow r;
  r.time = t;
  r.lat_deg = 78.2 + i * 1e-6;
  r.lon_deg = 15.6 - i * 1e-6;
  r.height_m = 40.0 + i;
  r.heading_deg = (i % 3600) * 0.1;
  r.speed_mps = 3.0 + (i % 7);
  r.vn_mps = 1.5;
  r.ve_mps = -2.25;
  r.sigma_north_m = 10.0 + i * 0.5;
  r.sigma_east_m = 11.0 + i * 0.25;
  r.sigma_height_m = 20.0;
  r.sigma_heading_deg = 0.125;
  r.gyro_mode = i % 2 == 0 ? "gyrocompass" : "directional";
  r.status = i % 5 == 0 ? "degraded" : "ok";
  return r;
}

inline nav::NavigatorState navigator_state(double seed) {
  nav::NavigatorState s;
  s.time_s = 1234.5 + seed;
  s.position = {1.3658 + seed * 1e-7, 0.2722 - seed * 1e-7, 41.5};
  s.heading_adjustment_rad = -0.0123456789;
  s.metres_per_pulse = 0.8412345;
  s.mode = nav::GyroMode::directional;
  for (int i = 0; i < nav::kStates; ++i) s.x(i) = (i + 1) * 0.1 / 3.0 + seed;  // not exact in binary
  for (int i = 0; i < nav::kStates; ++i) {
    for (int j = 0; j < nav::kStates; ++j) s.P(i, j) = (i == j ? 1.0 : 0.01) * std::exp(0.3 * (i - j)) / 7.0 + seed;
  }
  s.height_msl_m = 39.75;
  s.heading_initialised = false;
  return s;
}

// An interval of the smoother's record with every matrix filled (symmetric covariances, zeros where
// the filter has them: the pinned x4 row and column) from the seed.
inline SmootherStepRow smoother_step_row(std::optional<UtcTime> t, std::int64_t sequence, bool updated,
                                         double seed = 0) {
  SmootherStepRow r;
  r.time = t;
  r.status = "degraded";
  nav::SmootherStep& s = r.step;
  s.sequence = sequence;
  s.updated = updated;
  s.t_start_s = 100.0 + seed;
  s.t_s = 101.25 + seed;
  for (int i = 0; i < nav::kStates; ++i) {
    s.x_pred(i) = 0.1 * (i + 1) + seed;
    s.x_post(i) = updated ? s.x_pred(i) - 0.03 * i : s.x_pred(i);
    s.x(i) = updated && i >= nav::kSpeedFactor ? 0.0 : s.x_post(i);
    for (int j = 0; j < nav::kStates; ++j) {
      s.phi(i, j) = i == j ? 1.0 - 1e-4 * i : (i >= nav::kSpeedFactor && j >= nav::kGyroDrift ? 0.7 * j + seed : 0.0);
      s.p_pred(i, j) = i == j ? 10.0 * (i + 1) + seed : 1.0 / (1 + i + j);
    }
  }
  s.p_pred.row(nav::kGyroDrift).setZero();
  s.p_pred.col(nav::kGyroDrift).setZero();
  s.x_pred(nav::kGyroDrift) = s.x_post(nav::kGyroDrift) = s.x(nav::kGyroDrift) = 0;
  s.p_post = updated ? nav::StateMatrix(0.5 * s.p_pred) : s.p_pred;
  s.solution = {1.1 + seed, -1.7, 120.5, 0.5, 9.75, nav::GyroMode::directional};
  return r;
}

inline SnapshotRow snapshot_row(UtcTime t, double seed = 0) {
  SnapshotRow r;
  r.time = t;
  r.vehicle_id = "BV206-7";
  r.config_fingerprint = "0123456789abcdef";
  r.state = navigator_state(seed);
  r.calibration.push_back({CalibrationKind::odometer_scale, {0.8412345}, utc_s(-86400), "survey drive"});
  r.calibration.push_back({CalibrationKind::magnetic,
                           {0.01, -0.002, 0.003, 0.0004, -0.0005, 0.2},
                           utc_s(-3600),
                           "calibration circle"});
  return r;
}

}  // namespace plans::storage::test
