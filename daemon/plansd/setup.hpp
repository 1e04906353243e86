// What plansd's two modes (live and replay) share: the filter's configuration from the daemon's,
// and the data it needs (magnetic model, elevation map).
#pragma once

#include <memory>

#include "api/auth.hpp"
#include "daemon/config/config.hpp"
#include "daemon/core/filter_core.hpp"
#include "daemon/core/log.hpp"
#include "filter/geomag.hpp"
#include "filter/terrain.hpp"

namespace plans::plansd {

daemon::CoreConfig core_config(const config::DaemonConfig& c);
// The logger's threshold for [log] level.
daemon::Level log_threshold(config::LogLevel level);

struct Data {
  geomag::MagneticModel model;
  terrain::ElevationMap map;
};
// Loads config.filter.magnetic_model and the default elevation map; throws geodata::DataError naming
// the file.
std::unique_ptr<Data> load_data(const config::DaemonConfig& c);

// Who may use the API: the token from [api] token_file (none when "" or unreadable: writes are
// refused, and the log says why), and whether reads need it (a listen address that is not
// loopback). Throws std::runtime_error when such an address has no token: plansd must not serve
// the vehicle's position to a network without one.
api::AuthConfig api_auth(const config::ApiConfig& api, daemon::Logger& log);

}  // namespace plans::plansd
