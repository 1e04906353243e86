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
  return core;
}

std::unique_ptr<Data> load_data(const config::DaemonConfig& c) {
  return std::make_unique<Data>(Data{geodata::load_magnetic_model(c.filter.magnetic_model),
                                     geodata::load_default_elevation_map()});
}

}  // namespace plans::plansd
