// Shared by the plans-sim record tests (test_record*.cpp): a temporary directory, reading the
// session's files back (lines, "(seconds.micro) sentence" lines, truth.csv), recording a scenario,
// and distances and angle differences for comparing with the truth.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "bridges/nmea/clock.hpp"
#include "filter/geodesy.hpp"
#include "sim/record.hpp"

namespace plans::sim::test {

namespace fs = std::filesystem;

// A fresh directory under the system's temp dir, removed at the end of the test.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag)
      : path(fs::temp_directory_path() / ("plans-record-" + tag + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

inline RecordResult record(const std::string& scenario, double hours, std::uint64_t seed, const fs::path& dir) {
  const Scenario s = *find_scenario(scenario);
  const Environment env = Environment::load(s);
  return record_session(s, sensor_model(s), env, {dir, hours, seed});
}

// "(0489110400.250000) $GPGGA,..." → µs since 1970 and the sentence.
struct NmeaLine {
  std::int64_t us = -1;
  std::string sentence;
};
inline NmeaLine split(const std::string& line) {
  NmeaLine out;
  const auto dot = line.find('.'), close = line.find(") ");
  if (line.size() < 4 || line[0] != '(' || dot == std::string::npos || close == std::string::npos ||
      close != dot + 7) {
    return out;
  }
  std::int64_t s = 0, us = 0;
  const char* b = line.data();
  if (std::from_chars(b + 1, b + dot, s).ptr != b + dot) return out;
  if (std::from_chars(b + dot + 1, b + close, us).ptr != b + close) return out;
  out.us = s * 1'000'000 + us;
  out.sentence = line.substr(close + 2);
  return out;
}

struct TruthRow {
  double unix_s, lat_deg, lon_deg, height_m, heading_deg, speed_mps;
};
// Rows by whole second since 1970.
inline std::map<long long, TruthRow> read_truth(const fs::path& p) {
  const auto lines = lines_of(p);
  std::map<long long, TruthRow> out;
  EXPECT_FALSE(lines.empty());
  if (lines.empty()) return out;
  EXPECT_EQ(lines[0], "time,lat_deg,lon_deg,height_m,heading_deg,speed_mps");
  for (std::size_t i = 1; i < lines.size(); ++i) {
    nmea::Date d;
    int hh = 0, mm = 0, ss = 0, ms = 0;
    TruthRow r{};
    const int n = std::sscanf(lines[i].c_str(), "%4d-%2d-%2dT%2d:%2d:%2d.%3dZ,%lf,%lf,%lf,%lf,%lf", &d.year, &d.month,
                              &d.day, &hh, &mm, &ss, &ms, &r.lat_deg, &r.lon_deg, &r.height_m, &r.heading_deg,
                              &r.speed_mps);
    EXPECT_EQ(n, 12) << "truth.csv line " << i + 1 << ": " << lines[i];
    r.unix_s = nmea::unix_time_s(d, hh * 3600.0 + mm * 60.0 + ss + ms / 1000.0);
    out[std::llround(r.unix_s)] = r;
  }
  return out;
}

// Horizontal distance, m (a sphere of the mean radius: plenty for a 50 m tolerance).
inline double distance_m(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg) {
  constexpr double r = 6371000.0;
  const double dn = (lat2_deg - lat1_deg) * geodesy::deg * r;
  const double de = (lon2_deg - lon1_deg) * geodesy::deg * r * std::cos(lat1_deg * geodesy::deg);
  return std::hypot(dn, de);
}

inline double angle_diff_deg(double a, double b) { return std::abs(std::remainder(a - b, 360.0)); }

}  // namespace plans::sim::test
