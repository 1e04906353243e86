#include "tools/plansctl/calibration.hpp"

#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "api/time.hpp"
#include "filter/geodesy.hpp"
#include "storage/fault.hpp"
#include "storage/reader.hpp"
#include "storage/row_io.hpp"
#include "storage/schema.hpp"
#include "storage/sqlite.hpp"

namespace plans::plansctl {

using cli::Options;
using cli::UsageError;
using storage::CalibrationKind;
using storage::CalibrationRow;

namespace {

constexpr std::array kKinds{CalibrationKind::magnetic, CalibrationKind::odometer_scale,
                            CalibrationKind::gyro_misalignment};

// The value options of each kind, in the order of the row's values (rows.hpp).
const std::vector<std::string>& value_options(CalibrationKind kind) {
  static const std::vector<std::string> magnetic{"c0-deg", "a1-deg", "b1-deg",
                                                 "a2-deg", "b2-deg", "declination-deg"};
  static const std::vector<std::string> odometer{"metres-per-pulse"};
  static const std::vector<std::string> gyro{"deg"};
  switch (kind) {
    case CalibrationKind::magnetic: return magnetic;
    case CalibrationKind::odometer_scale: return odometer;
    case CalibrationKind::gyro_misalignment: return gyro;
  }
  return gyro;  // unreachable: every kind is listed
}

std::string kind_names() {
  std::string s;
  for (const auto k : kKinds) s += (s.empty() ? "" : ", ") + std::string(storage::name(k));
  return s;
}

std::string option_list(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "--" : ", --") + n;
  return s;
}

std::string significant(double v) {
  std::ostringstream s;
  s << std::setprecision(7) << v;
  return s.str();
}

// An angle option in degrees, finite and within ±180°, as radians.
double angle_rad(const Options& opt, const std::string& name) {
  return opt.number(name, -180, 180) * geodesy::deg;
}

double metres_per_pulse(const Options& opt) {
  const std::string name = "metres-per-pulse";
  const double v = opt.number(name, -std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
  if (!(v > 0)) throw UsageError("--" + name + ": " + *opt.value(name) + " must be > 0 (metres per odometer pulse)");
  if (v < kMinMetresPerPulse || v > kMaxMetresPerPulse) {
    std::ostringstream msg;
    msg << "--" << name << ": " << *opt.value(name) << " m/pulse is outside the sane range [" << kMinMetresPerPulse
        << ", " << kMaxMetresPerPulse
        << "] (metres, not mm or cm: the report's odometer gives 0.2094, a DMU 0.0027)";
    throw UsageError(msg.str());
  }
  return v;
}

// 1 + d′(θ) must stay ≥ kMinHeadingSlope (see calibration.hpp); d′ from the series' derivative.
void check_heading_slope(const std::vector<double>& v) {
  const double a1 = v[1], b1 = v[2], a2 = v[3], b2 = v[4];
  constexpr int kGrid = 3600;  // 0.1° steps; the fastest term, 2θ, has a period of 180°
  double worst = std::numeric_limits<double>::infinity();
  double worst_heading_rad = 0;
  for (int i = 0; i < kGrid; ++i) {
    const double t = 2 * geodesy::pi * i / kGrid;
    const double slope = 1 + a1 * std::cos(t) - b1 * std::sin(t) + 2 * a2 * std::cos(2 * t) - 2 * b2 * std::sin(2 * t);
    if (slope < worst) {
      worst = slope;
      worst_heading_rad = t;
    }
  }
  if (worst >= kMinHeadingSlope) return;
  std::ostringstream msg;
  msg << std::setprecision(3) << "--a1-deg, --b1-deg, --a2-deg, --b2-deg: the deviation curve is too steep: the raw "
      << "heading's slope against the true heading falls to " << worst << " at true heading " << std::fixed
      << std::setprecision(1) << worst_heading_rad / geodesy::deg << "° (at least " << std::setprecision(2)
      << kMinHeadingSlope << " is needed for the correction to have a unique inverse; are the coefficients in "
      << "degrees?)";
  throw UsageError(msg.str());
}

std::string method_option(const Options& opt) {
  const std::string method = opt.value("method").value_or("entered");
  if (method.empty()) throw UsageError("--method: expected a description such as 'survey drive', got ''");
  if (method.size() > 200) throw UsageError("--method: at most 200 characters, got " + std::to_string(method.size()));
  for (const char c : method) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      throw UsageError("--method: control characters (newline, tab, …) are not allowed");
    }
  }
  return method;
}

storage::UtcTime obtained_option(const Options& opt, storage::UtcTime now) {
  const auto text = opt.value("obtained");
  if (!text) return now;
  const auto t = api::parse_utc(*text);
  if (!t) {
    throw UsageError("--obtained: '" + *text +
                     "' is not an ISO 8601 time with a zone, such as 2026-01-02T03:04:05Z, or a date 2026-01-02");
  }
  if (*t > now + kMaxObtainedAhead) {
    throw UsageError("--obtained: " + *text + " is in the future (now is " + api::format_utc(now, 0) +
                     "); a calibration from the future would stay the latest until then");
  }
  return *t;
}

}  // namespace

const std::set<std::string>& add_options() {
  static const std::set<std::string> names = [] {
    std::set<std::string> s{"db", "kind", "method", "obtained"};
    for (const auto k : kKinds) s.insert(value_options(k).begin(), value_options(k).end());
    return s;
  }();
  return names;
}

CalibrationRow calibration_from_options(const Options& opt, storage::UtcTime now) {
  const auto kind_text = opt.value("kind");
  if (!kind_text) throw UsageError("--kind is required (one of " + kind_names() + ")");
  const auto kind = storage::parse_calibration_kind(*kind_text);
  if (!kind) throw UsageError("--kind: unknown kind '" + *kind_text + "' (known: " + kind_names() + ")");
  const auto& mine = value_options(*kind);
  for (const auto other : kKinds) {
    if (other == *kind) continue;
    for (const auto& name : value_options(other)) {
      if (opt.has(name)) {
        throw UsageError("--" + name + " does not apply to --kind " + *kind_text + " (it takes " +
                         option_list(mine) + ")");
      }
    }
  }

  CalibrationRow row;
  row.kind = *kind;
  switch (*kind) {
    case CalibrationKind::odometer_scale: row.values = {metres_per_pulse(opt)}; break;
    case CalibrationKind::gyro_misalignment: row.values = {angle_rad(opt, "deg")}; break;
    case CalibrationKind::magnetic:
      for (const auto& name : mine) row.values.push_back(angle_rad(opt, name));
      check_heading_slope(row.values);
      break;
  }
  row.method = method_option(opt);
  row.obtained = obtained_option(opt, now);
  storage::check(row);
  return row;
}

std::string describe_values(const CalibrationRow& row) {
  switch (row.kind) {
    case CalibrationKind::odometer_scale: return significant(row.values.at(0)) + " m/pulse";
    case CalibrationKind::gyro_misalignment: return significant(row.values.at(0) / geodesy::deg) + "°";
    case CalibrationKind::magnetic: {
      static constexpr std::array<const char*, 6> names{"c0", "a1", "b1", "a2", "b2", "declination"};
      std::string s;
      for (std::size_t i = 0; i < names.size(); ++i) {
        s += std::string(i == 0 ? "" : " ") + names[i] + " " + significant(row.values.at(i) / geodesy::deg) + "°";
      }
      return s;
    }
  }
  return "?";
}

nlohmann::ordered_json to_json(const CalibrationRow& row, std::optional<std::int64_t> id) {
  nlohmann::ordered_json j;
  if (id) j["id"] = *id;
  j["kind"] = storage::name(row.kind);
  j["obtained"] = storage::iso8601(row.obtained);
  j["method"] = row.method;
  const auto& names = value_options(row.kind);
  for (std::size_t i = 0; i < names.size() && i < row.values.size(); ++i) {
    std::string key = names[i];
    if (row.kind == CalibrationKind::gyro_misalignment) key = "misalignment-deg";
    for (char& c : key) c = c == '-' ? '_' : c;
    j[key] = row.kind == CalibrationKind::odometer_scale ? row.values[i] : row.values[i] / geodesy::deg;
  }
  j["values"] = row.values;
  return j;
}

AddResult add_calibration(const std::filesystem::path& database, const CalibrationRow& row, storage::UtcTime now) {
  storage::OpenOptions oo;
  oo.busy_timeout = kCalibrationBusyTimeout;
  oo.create_fresh_if_unusable = false;  // a refused file is the operator's to look at, never ours to move
  AddResult result;
  try {
    storage::OpenResult opened = storage::open_or_create(database, oo);
    result.created = opened.created;
    result.notice = opened.notice;
    {
      storage::RowInserter insert(opened.db);
      storage::Transaction tx(opened.db);
      insert.insert(row);
      insert.insert(storage::EventRow{now, storage::EventKind::calibration,
                                      "calibration entered: " + std::string(storage::name(row.kind)) + " " +
                                          describe_values(row) + " (method: " + row.method +
                                          "; obtained " + api::format_utc(row.obtained, 0) + ")"});
      tx.commit();
    }
  } catch (const storage::UnusableDatabase& e) {
    throw std::runtime_error(database.string() + ": " + e.reason() +
                             "; refusing to write to it, the file is left as it is");
  } catch (const storage::StorageError& e) {
    if (storage::classify(e).kind == storage::FaultKind::locked) {
      throw std::runtime_error(std::string(e.what()) +
                               "; another program (plansd?) held the write lock for more than " +
                               std::to_string(kCalibrationBusyTimeout.count()) + " ms: nothing was written, try again");
    }
    throw;
  }
  result.latest = storage::Reader(database, kCalibrationBusyTimeout).latest_calibration(row.kind);
  return result;
}

CalibrationListing list_calibrations(const std::filesystem::path& database) {
  // The Reader checks the file (present, a PLANS database at this schema version) and says why not.
  CalibrationListing listing;
  listing.history = storage::Reader(database, kCalibrationBusyTimeout).calibration_history();
  for (const auto kind : kKinds) {
    std::optional<StoredCalibration> first;
    for (const auto& c : listing.history) {
      if (c.row.kind == kind) {
        first = c;
        break;
      }
    }
    listing.latest.emplace_back(kind, first);
  }
  return listing;
}

}  // namespace plans::plansctl
