// plans-sim: the PLANS scenario simulator.
#include <exception>
#include <iostream>
#include <span>
#include <string>
#include <vector>

#include "sim/cli/commands.hpp"
#include "tools/plansctl/args.hpp"

namespace {

constexpr const char* kUsage = R"(usage: plans-sim COMMAND [OPTIONS]

Simulates a vehicle with the report's sensor errors (DREO Report 948, §3 and §7), a Transit-type
constellation and GNSS windows, and runs the real PLANS filter on it.

Commands:
  scenarios    list the scenarios (the report's four first)
  montecarlo   seeded runs of a scenario: RMS errors, containment of the 95 % ellipse, NEES
  accuracy     the report's four scenarios side by side with the report's table; writes the
               table and SVG plots into docs/accuracy.md and docs/accuracy/
  record       write a session (can.log, nmea.log, truth.csv, session.toml) for plansd --replay

Run 'plans-sim COMMAND --help' for the options of a command.
Shipped data (magnetic models, elevation) is found in $PLANS_DATA_DIR, beside the program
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
  namespace cli = plans::sim::cli;
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    (args.empty() ? std::cerr : std::cout) << kUsage;
    return args.empty() ? 2 : 0;
  }
  const Command commands[] = {
      {"scenarios", cli::run_scenarios, cli::scenarios_help},
      {"montecarlo", cli::run_montecarlo, cli::montecarlo_help},
      {"accuracy", cli::run_accuracy, cli::accuracy_help},
      {"record", cli::run_record, cli::record_help},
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
      std::cerr << "plans-sim " << c.name << ": " << e.what() << "\n(see 'plans-sim " << c.name
                << " --help')\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "plans-sim " << c.name << ": " << e.what() << "\n";
      return 1;
    }
  }
  std::cerr << "plans-sim: unknown command '" << args[0] << "'\n\n" << kUsage;
  return 2;
}
