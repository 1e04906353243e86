// plans-sim record: one simulated drive as a recorded session for plansd --replay.
#include <filesystem>
#include <ostream>
#include <system_error>

#include "sim/cli/commands.hpp"
#include "sim/cli/common.hpp"
#include "sim/record.hpp"
#include "tools/cli/args.hpp"

namespace plans::sim::cli {

using plans::cli::Options;
using plans::cli::UsageError;

const char* const record_help = R"(usage: plans-sim record --scenario NAME --hours H --out DIR [--seed S] [--force]

Runs one simulation of the scenario (as one run of 'plans-sim montecarlo') and writes what its
sensors emitted as a session that 'plansd --replay DIR' reads:
  DIR/can.log       candump -l lines on can0, the default layout (base 0x300): ODOMETER and GYRO at
                    4 Hz, FLUXVALVE at 1 Hz, BARO every 10 s, each with its rolling counter and CRC
  DIR/nmea.log      "(seconds.micro) $..." lines: $GPZDA once a second; $GPGGA, $GPRMC, $GPGST and
                    $GPGSA at each GNSS fix (in the scenario's windows); $PPLTF for each Transit-type
                    fix when the receiver reports it
  DIR/truth.csv     time,lat_deg,lon_deg,height_m,heading_deg,speed_mps of the true drive, 1 Hz
  DIR/session.toml  what an operator would enter: gyro mode, magnetic model, start, odometer scale
  DIR/calibration_truth.json  with --scenario calibration-drives only: the errors it set (flux-valve
                    deviation as the filter's five coefficients at the site, gyro misalignment, odometer
                    scale) and when its survey drive and magnetic swing happen, for checking the
                    calibration drives (docs/operations.md "Calibration drives")
Time: the scenario's epoch (00:00:00 UTC of its decimal year's day) plus the simulation's clock. The
same scenario, seed and hours give byte-identical files.
  --scenario NAME  one of 'plans-sim scenarios'
  --hours H        simulated hours, 0.01..240
  --out DIR        created if missing
  --seed S         0..2^53 (default 1; run r of 'montecarlo --seed S' is seed S + r)
  --force          replace a session DIR already holds (without it, a DIR with can.log is refused)
Prints one line: frames, sentences, fixes and bytes written.
)";

int run_record(std::span<const std::string> args, std::ostream& out) {
  const Options opt(args, {"scenario", "hours", "out", "seed"}, {"force"});
  opt.max_positional(0);
  const Scenario s = scenario_option(opt);
  RecordOptions ro;
  ro.hours = opt.number("hours", 0.01, 240);
  ro.seed = static_cast<std::uint64_t>(integer_option(opt, "seed", 0, 9007199254740992.0, 1));
  const auto dir = opt.value("out");
  if (!dir) throw UsageError("--out is required");
  if (dir->empty()) throw UsageError("--out: expected a directory, got ''");
  ro.dir = *dir;
  std::error_code ec;
  if (std::filesystem::exists(ro.dir / "can.log", ec) && !opt.flag("force")) {
    throw UsageError("--out: '" + ro.dir.string() + "' already holds can.log (--force replaces the session)");
  }
  if (std::filesystem::exists(ro.dir, ec) && !std::filesystem::is_directory(ro.dir, ec)) {
    throw UsageError("--out: '" + ro.dir.string() + "' exists and is not a directory");
  }
  const SensorModel sensors = sensor_model(s);
  const auto env = Environment::load(s);
  const auto r = record_session(s, sensors, env, ro);
  const auto& c = r.counts;
  out << s.name << ", seed " << ro.seed << ", " << ro.hours << " h → " << ro.dir.string() << ": " << c.frames
      << " CAN frames, " << c.sentences << " NMEA sentences, " << c.fixes << " Transit-type fixes, "
      << c.bytes << " bytes\n";
  return 0;
}

}  // namespace plans::sim::cli
