#include "bus/snapshot.hpp"

#include <type_traits>

#include "bus/measurement.hpp"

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

std::uint64_t LogFindings::refused_total() const {
  std::uint64_t n = 0;
  for (const auto& [reason, count] : refused) n += count;
  return n;
}

std::uint64_t LogFindings::rejected_total() const {
  std::uint64_t n = 0;
  for (const auto& [reason, count] : rejected) n += count;
  return n;
}

std::string_view name(Health h) {
  switch (h) {
    case Health::ok: return "ok";
    case Health::degraded: return "degraded";
    case Health::fault: return "fault";
  }
  return "?";
}

SensorId sensor_of(const Payload& p) {
  return std::visit(
      [](const auto& m) -> SensorId {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, OdometerSample>) return SensorId::odometer;
        else if constexpr (std::is_same_v<T, GyroSample>) return SensorId::gyro;
        else if constexpr (std::is_same_v<T, MagneticHeadingSample>) return SensorId::fluxvalve;
        else if constexpr (std::is_same_v<T, MagneticFieldSample>) return SensorId::mag3;
        else if constexpr (std::is_same_v<T, AttitudeSample>) return SensorId::attitude;
        else if constexpr (std::is_same_v<T, BaroSample>) return SensorId::baro;
        else if constexpr (std::is_same_v<T, Rejected>) return m.sensor;
        else return SensorId::receiver;
      },
      p);
}

}  // namespace plans::bus
