// plansctl calibration: entering calibrations into the database and listing them (storage's
// calibration table; plansd loads the latest of each kind when it starts).
//
// Units: on the command line and in the JSON output, the odometer scale is in metres per pulse and
// every angle in degrees; in the row (storage/rows.hpp) angles are radians. Signs as rows.hpp and
// filter/calibration.hpp: gyro misalignment = true − gyro heading (+cw); deviation
// d(θ) = c0 + a1 sin θ + b1 cos θ + a2 sin 2θ + b2 cos 2θ; declination +east of true north.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "filter/calibration.hpp"
#include "storage/reader.hpp"
#include "storage/rows.hpp"
#include "tools/cli/args.hpp"

namespace plans::plansctl {

inline constexpr const char* kDefaultDatabase = "/var/lib/plans/plans.db";
// How long an add waits for plansd's write lock (its commits take milliseconds) before giving up.
inline constexpr std::chrono::milliseconds kCalibrationBusyTimeout{2000};

// The sane range of an odometer scale, m/pulse: the report's odometer gives 0.2094, a DMU 0.0027;
// a value outside is a typing or unit mistake (mm or cm instead of m).
inline constexpr double kMinMetresPerPulse = 1e-4;
inline constexpr double kMaxMetresPerPulse = 10.0;
// The deviation curve must keep the raw heading increasing with the true heading, 1 + d′(θ) ≥ this
// everywhere, or its correction has no unique inverse: the limit the filter's own magnetic
// calibration accepts.
inline constexpr double kMinHeadingSlope = calibration::MagneticCalibrationOptions{}.min_heading_slope;
// An --obtained time further than this in the future is refused: it would stay the latest of its
// kind until then, hiding every calibration made meanwhile.
inline constexpr std::chrono::minutes kMaxObtainedAhead{10};

// The options of `calibration add` that take a value.
const std::set<std::string>& add_options();

// The row `calibration add` writes, from its options (--kind, the kind's values, --method,
// --obtained); `now` is the default obtained time. Throws cli::UsageError naming the option for a
// missing, malformed or implausible value, an unknown kind (listing the kinds) or an option of
// another kind.
storage::CalibrationRow calibration_from_options(const cli::Options& opt, storage::UtcTime now);

// The values in the command line's units, 7 significant digits: "0.2101 m/pulse" (odometer_scale),
// "0.35°" (gyro_misalignment), "c0 0.5° a1 1.2° b1 -0.3° a2 0.1° b2 0.05° declination -13.5°".
std::string describe_values(const storage::CalibrationRow& row);

// {"id" (when given), "kind", "obtained" (ISO 8601 UTC, µs), "method", the values by name in the
// command line's units ("metres_per_pulse"; "misalignment_deg"; "c0_deg", "a1_deg", "b1_deg",
// "a2_deg", "b2_deg", "declination_deg"), "values" (as stored: m/pulse or rad)}.
nlohmann::ordered_json to_json(const storage::CalibrationRow& row, std::optional<std::int64_t> id = std::nullopt);

struct AddResult {
  bool created = false;     // the database did not exist (or was empty) and was created
  std::string notice;       // open_or_create's notice (created, migrated)
  // The latest of the row's kind after the add: the row itself, unless one obtained later exists.
  std::optional<storage::CalibrationRow> latest;
};

// Writes the row and an event "calibration entered: …" (time `now`) in one transaction, through
// storage's open_or_create: a missing database is created, an older schema migrated, and a file
// that is not a usable PLANS database refused and left untouched. Works beside a running plansd
// (WAL); waits at most kCalibrationBusyTimeout for its write lock. Throws std::runtime_error naming
// the file.
AddResult add_calibration(const std::filesystem::path& database, const storage::CalibrationRow& row,
                          storage::UtcTime now);

using storage::StoredCalibration;

struct CalibrationListing {
  // Every calibration, newest obtained first (ties: the later entered first) — the order in which
  // storage::Reader::latest_calibration picks the one plansd loads.
  std::vector<StoredCalibration> history;
  // The first of each kind in `history`, in the order magnetic, odometer_scale, gyro_misalignment;
  // nothing for a kind never calibrated.
  std::vector<std::pair<storage::CalibrationKind, std::optional<StoredCalibration>>> latest;
};

// Reads the database read-only. Throws std::runtime_error naming the file if it is missing, not a
// PLANS database or at another schema version.
CalibrationListing list_calibrations(const std::filesystem::path& database);

}  // namespace plans::plansctl
