// plansctl: the PLANS command-line client and offline tools.
#include "tools/cli/program.hpp"
#include "tools/plansctl/commands.hpp"

namespace {

constexpr const char* kUsage = R"(usage: plansctl COMMAND [OPTIONS]

Client of a running plansd (--url URL, default http://127.0.0.1:8947):
  status    health: overall status, problems, and per sensor last input, rate, frames, errors
  position  the current position (UTM/UPS, MGRS), heading, speed and their 1σ
  track     the stored 1 Hz track      } --since TIME --until TIME --limit N; or offline from a
  fixes     the stored fixes           } database file with --db FILE; as a table, --csv or
  events    the stored events          } --json
  waypoint  add, list or rm the stored waypoints (writes need --token-file)
  route     set the route through waypoints
  steer     the heading to steer on the route's active leg
  export    the stored track as a file: geojson or gpx (--since, --until, --smoothed, --out FILE)
  calibrate the calibration drives: 'magnetic start|stop|cancel' (the swing), 'survey start|stop
            --lat --lon' (odometer scale, gyro misalignment); stored and applied by plansd

Offline tools (no daemon needed):
  geomag    magnetic field (declination, inclination, H, X, Y, Z, F and rates) from WMM2025 or IGRF-14
  convert   latitude/longitude to UTM (or UPS beyond 84°N / 80°S) and MGRS
  nmea      decode a file of NMEA sentences (receiver capture or recorded session)

Database (--db FILE, default /var/lib/plans/plans.db):
  calibration  list the calibrations plansd loads at start, or add one (odometer scale, gyro
               misalignment, magnetic deviation)
  smooth       the fixed-interval smoother over the stored drive: the smoothed track into the
               database (served by /api/v1/track?smoothed=true) and --csv OUT

Operator commands (--url URL, --token-file FILE, default /etc/plans/api-token):
  fix          a manual position fix at a known point (--lat/--lon or --mgrs, --sigma, --time)
  start        the start position (and heading) before the first fix
  mode         the gyro mode, odometer-invalid mode, or a DG reset (mode dg-reset)

Run 'plansctl COMMAND --help' for the options of a command. Add --json for machine-readable output.
Shipped data (magnetic models, elevation, geoid) is found in $PLANS_DATA_DIR, beside the program
(share/plans) or in /usr/share/plans.

Exit status: 0 done, 1 failed, 2 bad usage; status also 3 degraded, 4 fault (like systemctl is-active).
)";

}  // namespace

int main(int argc, char** argv) {
  namespace ctl = plans::plansctl;
  using plans::cli::Io;
  const plans::cli::Program program{
      "plansctl",
      kUsage,
      {
          {"geomag", ctl::run_geomag, ctl::geomag_help},
          {"convert", ctl::run_convert, ctl::convert_help},
          {"nmea",
           [](std::span<const std::string> a, const Io& io) { return ctl::run_nmea(a, io.in, io.out, io.err); },
           ctl::nmea_help},
          {"status", ctl::run_status, ctl::status_help},
          {"position", ctl::run_position, ctl::position_help},
          {"track", ctl::run_track, ctl::track_help},
          {"fixes", ctl::run_fixes, ctl::fixes_help},
          {"events", ctl::run_events, ctl::events_help},
          {"calibration", ctl::run_calibration, ctl::calibration_help},
          {"smooth", ctl::run_smooth, ctl::smooth_help},
          {"waypoint", ctl::run_waypoint, ctl::waypoint_help},
          {"route", ctl::run_route, ctl::route_help},
          {"steer", ctl::run_steer, ctl::steer_help},
          {"fix", ctl::run_fix, ctl::fix_help},
          {"start", ctl::run_start, ctl::start_help},
          {"mode", ctl::run_mode, ctl::mode_help},
          {"export", ctl::run_export, ctl::export_help},
          {"calibrate", ctl::run_calibrate, ctl::calibrate_help},
      }};
  return plans::cli::run_main(program, argc, argv);
}
