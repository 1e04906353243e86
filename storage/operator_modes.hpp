#pragma once
// The operator's modes (POST /api/v1/mode): kept in the database's meta table so that a restart,
// or a crash, does not forget them — an odometer-invalid mode set on drifting ice must not end when
// plansd restarts. Written by plansd once the filter has taken the command (WaypointStore), read by
// its start (Reader), applied as if entered before the start (daemon::CoreConfig).
#include <optional>

#include "filter/nav_state.hpp"
#include "storage/sqlite.hpp"

namespace plans::storage {

struct OperatorModes {
  std::optional<nav::GyroMode> gyro_mode;  // gyrocompass or directional; none: the unit's mode
  bool odometer_invalid = false;
  bool operator==(const OperatorModes&) const = default;
};

// meta keys "operator_gyro_mode" ("gyrocompass", "directional" or "unit") and
// "operator_odometer_invalid" ("on", "off"). None when they were never written; a value this
// program does not know is a StorageError naming it.
std::optional<OperatorModes> read_operator_modes(Database& db);
void write_operator_modes(Database& db, const OperatorModes& modes);

}  // namespace plans::storage
