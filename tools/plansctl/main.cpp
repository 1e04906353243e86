// plansctl: the PLANS command-line client and offline tools.
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "tools/plansctl/args.hpp"
#include "tools/plansctl/commands.hpp"

namespace {

constexpr const char* kUsage = R"(usage: plansctl COMMAND [OPTIONS]

Client of a running plansd (--url URL, default http://127.0.0.1:8947):
  status    health: overall status, problems, and per sensor last input, rate, frames, errors
  position  the current position (UTM/UPS, MGRS), heading, speed and their 1σ
  track     the stored track (--since TIME --until TIME --limit N)

Offline tools (no daemon needed):
  geomag    magnetic field (declination, inclination, H, X, Y, Z, F and rates) from WMM2025 or IGRF-14
  convert   latitude/longitude to UTM (or UPS beyond 84°N / 80°S) and MGRS
  nmea      decode a file of NMEA sentences (receiver capture or recorded session)

Run 'plansctl COMMAND --help' for the options of a command. Add --json for machine-readable output.
Shipped data (magnetic models, elevation, geoid) is found in $PLANS_DATA_DIR, beside the program
(share/plans) or in /usr/share/plans.

Exit status: 0 done, 1 failed, 2 bad usage.
)";

struct Command {
  const char* name;
  int (*run)(std::span<const std::string>, std::ostream&);
  const char* help;
};

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    (args.empty() ? std::cerr : std::cout) << kUsage;
    return args.empty() ? 2 : 0;
  }
  const Command commands[] = {
      {"geomag", plans::cli::run_geomag, plans::cli::geomag_help},
      {"convert", plans::cli::run_convert, plans::cli::convert_help},
      {"nmea",
       [](std::span<const std::string> a, std::ostream& out) {
         return plans::cli::run_nmea(a, std::cin, out, std::cerr);
       },
       plans::cli::nmea_help},
      {"status", plans::cli::run_status, plans::cli::status_help},
      {"position", plans::cli::run_position, plans::cli::position_help},
      {"track", plans::cli::run_track, plans::cli::track_help},
  };
  for (const auto& c : commands) {
    if (args[0] != c.name) continue;
    const std::span<const std::string> rest(args.begin() + 1, args.end());
    for (const auto& a : rest) {
      if (a == "--help" || a == "-h") {
        std::cout << c.help;
        return 0;
      }
    }
    try {
      return c.run(rest, std::cout);
    } catch (const plans::cli::UsageError& e) {
      std::cerr << "plansctl " << c.name << ": " << e.what() << "\n(see 'plansctl " << c.name
                << " --help')\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "plansctl " << c.name << ": " << e.what() << "\n";
      return 1;
    }
  }
  std::cerr << "plansctl: unknown command '" << args[0] << "'\n\n" << kUsage;
  return 2;
}
