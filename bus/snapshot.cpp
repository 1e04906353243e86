#include "bus/snapshot.hpp"

namespace plans::bus {

std::string_view name(SensorId s) {
  switch (s) {
    case SensorId::odometer: return "odometer";
    case SensorId::gyro: return "gyro";
    case SensorId::fluxvalve: return "fluxvalve";
    case SensorId::mag3: return "mag3";
    case SensorId::attitude: return "attitude";
    case SensorId::baro: return "baro";
    case SensorId::receiver: return "receiver";
  }
  return "?";
}

std::string_view name(Health h) {
  switch (h) {
    case Health::ok: return "ok";
    case Health::degraded: return "degraded";
    case Health::fault: return "fault";
  }
  return "?";
}

}  // namespace plans::bus
