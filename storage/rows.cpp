#include "storage/rows.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <stdexcept>

namespace plans::storage {
namespace {

template <typename Enum, std::size_t N>
std::optional<Enum> parse(const std::array<Enum, N>& all, std::string_view text) {
  for (Enum e : all) {
    if (name(e) == text) return e;
  }
  return std::nullopt;
}

// Equal as stored: the same value, or both NaN.
bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

template <typename Matrix>
bool same_bits(const Matrix& a, const Matrix& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

}  // namespace

std::string_view name(CalibrationKind kind) {
  switch (kind) {
    case CalibrationKind::magnetic: return "magnetic";
    case CalibrationKind::odometer_scale: return "odometer_scale";
    case CalibrationKind::gyro_misalignment: return "gyro_misalignment";
  }
  return "?";
}

std::optional<CalibrationKind> parse_calibration_kind(std::string_view text) {
  return parse(std::array{CalibrationKind::magnetic, CalibrationKind::odometer_scale,
                          CalibrationKind::gyro_misalignment},
               text);
}

std::size_t value_count(CalibrationKind kind) { return kind == CalibrationKind::magnetic ? 6 : 1; }

void check(const CalibrationRow& row) {
  if (row.values.size() != value_count(row.kind)) {
    throw std::invalid_argument("calibration '" + std::string(name(row.kind)) + "' needs " +
                                std::to_string(value_count(row.kind)) + " values, got " +
                                std::to_string(row.values.size()));
  }
}

void check(const SnapshotRow& row) {
  for (std::size_t i = 0; i < row.calibration.size(); ++i) {
    check(row.calibration[i]);
    for (std::size_t j = 0; j < i; ++j) {
      if (row.calibration[j].kind == row.calibration[i].kind) {
        throw std::invalid_argument("snapshot: calibration '" + std::string(name(row.calibration[i].kind)) +
                                    "' is in use twice; at most one of each kind");
      }
    }
  }
}

bool SnapshotRow::operator==(const SnapshotRow& o) const {
  const nav::NavigatorState& a = state;
  const nav::NavigatorState& b = o.state;
  return time == o.time && vehicle_id == o.vehicle_id && config_fingerprint == o.config_fingerprint &&
         same(a.time_s, b.time_s) && same(a.position.lat_rad, b.position.lat_rad) &&
         same(a.position.lon_rad, b.position.lon_rad) && same(a.position.height_m, b.position.height_m) &&
         same(a.heading_adjustment_rad, b.heading_adjustment_rad) &&
         same(a.metres_per_pulse, b.metres_per_pulse) && a.mode == b.mode && same_bits(a.x, b.x) &&
         same_bits(a.P, b.P) && same(a.height_msl_m, b.height_msl_m) &&
         a.heading_initialised == b.heading_initialised && calibration == o.calibration;
}

std::string_view name(FixSource source) {
  switch (source) {
    case FixSource::transit: return "transit";
    case FixSource::gnss: return "gnss";
    case FixSource::manual: return "manual";
  }
  return "?";
}

std::optional<FixSource> parse_fix_source(std::string_view text) {
  return parse(std::array{FixSource::transit, FixSource::gnss, FixSource::manual}, text);
}

std::string_view name(EventKind kind) {
  switch (kind) {
    case EventKind::mode_change: return "mode_change";
    case EventKind::dg_reset: return "dg_reset";
    case EventKind::sensor_fault: return "sensor_fault";
    case EventKind::sensor_recovery: return "sensor_recovery";
    case EventKind::calibration: return "calibration";
    case EventKind::restart: return "restart";
    case EventKind::resume: return "resume";
    case EventKind::cold_start: return "cold_start";
    case EventKind::storage_fault: return "storage_fault";
    case EventKind::storage_recovery: return "storage_recovery";
    case EventKind::retention: return "retention";
    case EventKind::waypoint_arrival: return "waypoint_arrival";
    case EventKind::odometer_invalid: return "odometer_invalid";
    case EventKind::start_position: return "start_position";
  }
  return "?";
}

std::optional<EventKind> parse_event_kind(std::string_view text) {
  return parse(std::array{EventKind::mode_change, EventKind::dg_reset, EventKind::sensor_fault,
                          EventKind::sensor_recovery, EventKind::calibration, EventKind::restart,
                          EventKind::resume, EventKind::cold_start, EventKind::storage_fault,
                          EventKind::storage_recovery, EventKind::retention, EventKind::waypoint_arrival,
                          EventKind::odometer_invalid, EventKind::start_position},
               text);
}

std::string_view gyro_mode_name(nav::GyroMode mode) {
  return nav::name(mode);
}

std::optional<nav::GyroMode> parse_gyro_mode(std::string_view text) {
  for (nav::GyroMode m : {nav::GyroMode::off, nav::GyroMode::settling, nav::GyroMode::gyrocompass,
                          nav::GyroMode::directional}) {
    if (gyro_mode_name(m) == text) return m;
  }
  return std::nullopt;
}

std::vector<std::byte> encode_doubles(std::span<const double> values) {
  std::vector<std::byte> out;
  out.reserve(values.size() * 8);
  for (double v : values) {
    const auto bits = std::bit_cast<std::uint64_t>(v);
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::byte>((bits >> (8 * i)) & 0xffu));
  }
  return out;
}

std::vector<double> decode_doubles(std::span<const std::byte> blob) {
  if (blob.size() % 8 != 0) {
    throw std::invalid_argument("a blob of doubles must hold a multiple of 8 bytes, got " +
                                std::to_string(blob.size()));
  }
  std::vector<double> out(blob.size() / 8);
  for (std::size_t k = 0; k < out.size(); ++k) {
    std::uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) {
      bits |= static_cast<std::uint64_t>(std::to_integer<unsigned>(blob[8 * k + static_cast<std::size_t>(i)]))
              << (8 * i);
    }
    out[k] = std::bit_cast<double>(bits);
  }
  return out;
}

std::string iso8601(UtcTime t) {
  const auto seconds = std::chrono::floor<std::chrono::seconds>(t);
  const auto micros = (t - seconds).count();
  const std::time_t tt = std::chrono::system_clock::to_time_t(seconds);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[48];
  const std::size_t n = std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char frac[16];
  std::snprintf(frac, sizeof frac, ".%06lldZ", static_cast<long long>(micros));
  return std::string(buf, n) + frac;
}

}  // namespace plans::storage
