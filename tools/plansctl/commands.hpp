// The plansctl subcommands. Each takes its arguments (after the subcommand name) and the streams to
// write to, and returns the process exit status: 0 done, 1 failed (e.g. a data file missing),
// 2 bad usage (cli::UsageError, reported by the caller).
#pragma once

#include <iosfwd>
#include <span>
#include <string>

#include "tools/cli/program.hpp"

namespace plans::plansctl {

int run_geomag(std::span<const std::string> args, std::ostream& out);
int run_convert(std::span<const std::string> args, std::ostream& out);
// Reads FILE, or `in` for "-"; invalid lines and the summary go to `err`.
int run_nmea(std::span<const std::string> args, std::istream& in, std::ostream& out,
             std::ostream& err);
// API client commands (--url, default http://127.0.0.1:8947): exit 1 when plansd cannot be reached
// or answers with an error.
int run_status(std::span<const std::string> args, std::ostream& out);
int run_position(std::span<const std::string> args, std::ostream& out);
// The stored record from the API (--url) or a database file (--db): table, --csv or --json.
int run_track(std::span<const std::string> args, const cli::Io& io);
int run_fixes(std::span<const std::string> args, const cli::Io& io);
int run_events(std::span<const std::string> args, const cli::Io& io);
// calibration list / add (--db, default /var/lib/plans/plans.db): exit 1 when the database cannot
// be read or written; notes go to io.err.
int run_calibration(std::span<const std::string> args, const cli::Io& io);
// smooth (--db): the fixed-interval smoother over the stored record; exit 1 when the database cannot
// be read or written or holds nothing to smooth.
int run_smooth(std::span<const std::string> args, const cli::Io& io);
// export geojson|gpx (--url): the stored track as GeoJSON or GPX from the API, to stdout or --out;
// exit 1 when plansd cannot be reached, refuses (e.g. 413: too many points) or the file cannot be
// written.
int run_export(std::span<const std::string> args, const cli::Io& io);

// waypoint add|list|rm, route set, steer (--url, --token-file for writes): exit 1 when plansd
// cannot be reached or refuses.
int run_waypoint(std::span<const std::string> args, const cli::Io& io);
int run_route(std::span<const std::string> args, const cli::Io& io);
int run_steer(std::span<const std::string> args, std::ostream& out);
// fix, start, mode (--url, --token-file): the operator's commands; exit 1 when plansd cannot be
// reached or refuses (fix: also when the fix is rejected).
int run_fix(std::span<const std::string> args, std::ostream& out);
int run_start(std::span<const std::string> args, std::ostream& out);
int run_mode(std::span<const std::string> args, std::ostream& out);
extern const char* const fix_help;
extern const char* const start_help;
extern const char* const mode_help;
// calibrate magnetic|survey start|stop|cancel (--url, --token-file): the calibration drives on a
// running plansd; exit 1 when it cannot be reached or refuses.
int run_calibrate(std::span<const std::string> args, std::ostream& out);

extern const char* const geomag_help;
extern const char* const convert_help;
extern const char* const nmea_help;
extern const char* const status_help;
extern const char* const position_help;
extern const char* const track_help;
extern const char* const fixes_help;
extern const char* const events_help;
extern const char* const calibration_help;
extern const char* const smooth_help;
extern const char* const waypoint_help;
extern const char* const route_help;
extern const char* const steer_help;
extern const char* const export_help;
extern const char* const calibrate_help;

}  // namespace plans::plansctl
