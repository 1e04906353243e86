#include "daemon/plansd/setup.hpp"

#include "geodata/geodata.hpp"

namespace plans::plansd {

daemon::CoreConfig core_config(const config::DaemonConfig& c) {
  daemon::CoreConfig core;
  core.filter = c.filter.navigator;
  core.late = c.filter.late_fix;
  core.start = c.filter.start;
  core.track_interval_s = c.storage.track_interval_s;
  core.state_interval_s = c.storage.snapshot_interval_s;
  // The sensors the integrator's guide (docs/interfaces.md) lists as needed; MAG3 and ATTITUDE are
  // optional (a strapdown magnetometer instead of, or beside, the flux valve).
  if (c.can.enabled) {
    core.expected = {bus::SensorId::odometer, bus::SensorId::gyro, bus::SensorId::fluxvalve, bus::SensorId::baro};
  }
  if (!c.receiver.device.empty()) core.expected.push_back(bus::SensorId::receiver);
  return core;
}

daemon::Level log_threshold(config::LogLevel level) {
  switch (level) {
    case config::LogLevel::debug: return daemon::Level::debug;
    case config::LogLevel::info: return daemon::Level::info;
    case config::LogLevel::notice: return daemon::Level::notice;
    case config::LogLevel::warning: return daemon::Level::warning;
    case config::LogLevel::err: return daemon::Level::err;
  }
  return daemon::Level::info;
}

std::unique_ptr<Data> load_data(const config::DaemonConfig& c) {
  return std::make_unique<Data>(Data{geodata::load_magnetic_model(c.filter.magnetic_model),
                                     geodata::load_default_elevation_map()});
}

}  // namespace plans::plansd
