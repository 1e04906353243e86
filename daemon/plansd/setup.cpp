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

api::AuthConfig api_auth(const config::ApiConfig& api, daemon::Logger& log) {
  api::AuthConfig auth;
  auth.reads_need_token = !api::is_loopback_host(api.listen.host);
  std::string why;
  if (api.token_file.empty()) {
    why = "[api] token_file is \"\"";
  } else {
    try {
      auth.token = api::read_token_file(api.token_file);
    } catch (const std::exception& e) {
      why = std::string("[api] token_file: ") + e.what();
    }
  }
  if (!auth.token && auth.reads_need_token) {
    throw std::runtime_error("api: refusing to listen on " + config::format_listen_address(api.listen) +
                             ", which is not a loopback address, without an API token (" + why +
                             "): create the token file or listen on 127.0.0.1");
  }
  if (!auth.token) log.warning("API writes are refused: no token (" + why + ")");
  return auth;
}

}  // namespace plans::plansd
