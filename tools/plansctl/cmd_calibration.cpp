// plansctl calibration list / add: the calibrations in the database that plansd loads at start.
#include <chrono>
#include <iomanip>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "api/time.hpp"
#include "tools/cli/args.hpp"
#include "tools/plansctl/calibration.hpp"
#include "tools/plansctl/commands.hpp"

namespace plans::plansctl {

using cli::Options;
using cli::UsageError;

const char* const calibration_help = R"(usage: plansctl calibration list [--db FILE] [--json]
       plansctl calibration add --kind KIND VALUES [--method TEXT] [--obtained TIME] [--db FILE]

The calibrations plansd applies, kept in its database (--db, default /var/lib/plans/plans.db).
plansd loads the latest of each kind, the one obtained last, when it starts; older ones stay in the
history.

list   the latest of each kind and the whole history, newest first.
  --json  print {"database", "latest": {"magnetic", "odometer_scale", "gyro_misalignment": a
          calibration or null}, "history": [calibrations]}, a calibration being {"id", "kind",
          "obtained" (ISO 8601 UTC), "method", its values by the JSON names below, "values" (as
          stored: m/pulse or rad)}

add    enter a calibration; an event "calibration entered: ..." is written with it.
  --kind odometer_scale      --metres-per-pulse M  odometer distance per pulse, m, in [0.0001, 10]
                                                   (JSON "metres_per_pulse")
  --kind gyro_misalignment   --deg D               true − gyro heading, degrees, +clockwise,
                                                   [-180, 180] (JSON "misalignment_deg")
  --kind magnetic            --c0-deg --a1-deg --b1-deg --a2-deg --b2-deg  the flux valve's
                             deviation d(θ) = c0 + a1 sin θ + b1 cos θ + a2 sin 2θ + b2 cos 2θ,
                             degrees, + when the valve reads clockwise of the truth, θ the true
                             heading; and --declination-deg D, the declination at the calibration
                             site (+east). All six required, each in [-180, 180]; the raw heading
                             must keep rising with the true one (1 + d′(θ) ≥ 0.25). (JSON "c0_deg",
                             "a1_deg", "b1_deg", "a2_deg", "b2_deg", "declination_deg")
  --method TEXT    how it was obtained: "calibration circle", "survey drive", ... (default "entered")
  --obtained TIME  when: ISO 8601 with a zone (2026-01-02T03:04:05Z) or a date (midnight UTC);
                   default now; at most 10 min ahead of this computer's clock
  --db FILE        created if missing (run as the user plansd runs as); a file that is not a usable
                   PLANS database is refused and left as it is. plansd may be running: the add waits
                   up to 2 s for its write lock.
Exit status: 0 done, 1 the database cannot be read or written, 2 bad usage.
)";

namespace {

std::string database_option(const Options& opt) {
  const std::string db = opt.value("db").value_or(kDefaultDatabase);
  if (db.empty()) throw UsageError("--db: expected a file, got ''");
  return db;
}

std::string obtained_text(const storage::CalibrationRow& row) {
  return api::format_utc(row.obtained, 0) + " (" + row.method + ")";
}

int list(std::span<const std::string> args, const cli::Io& io) {
  const Options opt(args, {"db"}, {"json"});
  opt.max_positional(0);
  const std::string db = database_option(opt);
  const CalibrationListing listing = list_calibrations(db);
  auto stored_json = [](const StoredCalibration& c) { return to_json(c.row, c.id); };
  if (opt.flag("json")) {
    nlohmann::ordered_json j;
    j["database"] = db;
    j["latest"] = nlohmann::ordered_json::object();
    for (const auto& [kind, c] : listing.latest) {
      j["latest"][std::string(storage::name(kind))] = c ? stored_json(*c) : nlohmann::ordered_json(nullptr);
    }
    j["history"] = nlohmann::ordered_json::array();
    for (const auto& c : listing.history) j["history"].push_back(stored_json(c));
    io.out << j.dump() << "\n";
    return 0;
  }
  io.out << "database " << db << "\nlatest of each kind (plansd loads these when it starts):\n";
  for (const auto& [kind, c] : listing.latest) {
    io.out << "  " << std::left << std::setw(19) << storage::name(kind) << std::right;
    if (c) {
      io.out << describe_values(c->row) << "  obtained " << obtained_text(c->row) << "  #" << c->id << "\n";
    } else {
      io.out << "none\n";
    }
  }
  io.out << "history, newest first: " << listing.history.size()
         << (listing.history.size() == 1 ? " calibration\n" : " calibrations\n");
  for (const auto& c : listing.history) {
    io.out << "  #" << std::left << std::setw(5) << c.id << api::format_utc(c.row.obtained, 0) << "  "
           << std::setw(19) << storage::name(c.row.kind) << std::right << describe_values(c.row) << "  ("
           << c.row.method << ")\n";
  }
  return 0;
}

int add(std::span<const std::string> args, const cli::Io& io) {
  const Options opt(args, add_options(), {});
  opt.max_positional(0);
  const std::string db = database_option(opt);
  const auto now = std::chrono::floor<std::chrono::microseconds>(std::chrono::system_clock::now());
  const storage::CalibrationRow row = calibration_from_options(opt, now);
  const AddResult r = add_calibration(db, row, now);
  if (r.created) io.out << r.notice << "\n";
  io.out << "added " << storage::name(row.kind) << " " << describe_values(row) << ", obtained "
         << obtained_text(row) << ", to " << db << "\n";
  if (r.latest && *r.latest != row) {
    io.err << "note: the " << storage::name(row.kind) << " obtained " << obtained_text(*r.latest) << ", "
           << describe_values(*r.latest) << ", is later and stays the latest: plansd loads that one\n";
  } else {
    io.out << "plansd loads it when it next starts\n";
  }
  return 0;
}

}  // namespace

int run_calibration(std::span<const std::string> args, const cli::Io& io) {
  if (args.empty()) throw UsageError("expected 'list' or 'add'");
  const std::span<const std::string> rest = args.subspan(1);
  if (args[0] == "list") return list(rest, io);
  if (args[0] == "add") return add(rest, io);
  throw UsageError("unknown subcommand '" + args[0] + "' (expected 'list' or 'add')");
}

}  // namespace plans::plansctl
