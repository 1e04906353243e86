#include "storage/operator_modes.hpp"

#include "storage/schema.hpp"

namespace plans::storage {
namespace {

constexpr std::string_view kGyroKey = "operator_gyro_mode";
constexpr std::string_view kOdometerKey = "operator_odometer_invalid";

}  // namespace

std::optional<OperatorModes> read_operator_modes(Database& db) {
  const auto gyro = read_meta(db, kGyroKey);
  const auto odometer = read_meta(db, kOdometerKey);
  if (!gyro && !odometer) return std::nullopt;
  OperatorModes m;
  if (gyro && *gyro == "gyrocompass") m.gyro_mode = nav::GyroMode::gyrocompass;
  else if (gyro && *gyro == "directional") m.gyro_mode = nav::GyroMode::directional;
  else if (gyro && *gyro != "unit") {
    throw StorageError("meta " + std::string(kGyroKey) + " is '" + *gyro + "' (gyrocompass, directional or unit)",
                       0, 0, db.path(), "");
  }
  if (odometer && *odometer == "on") m.odometer_invalid = true;
  else if (odometer && *odometer != "off") {
    throw StorageError("meta " + std::string(kOdometerKey) + " is '" + *odometer + "' (on or off)", 0, 0, db.path(), "");
  }
  return m;
}

void write_operator_modes(Database& db, const OperatorModes& m) {
  write_meta(db, kGyroKey, m.gyro_mode ? nav::name(*m.gyro_mode) : "unit");
  write_meta(db, kOdometerKey, m.odometer_invalid ? "on" : "off");
}

}  // namespace plans::storage
