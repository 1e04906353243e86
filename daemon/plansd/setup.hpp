// What plansd's two modes (live and replay) share: the filter's configuration from the daemon's,
// and the data it needs (magnetic model, elevation map).
#pragma once

#include <memory>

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

}  // namespace plans::plansd
