// plans-sim: the PLANS scenario simulator.
#include "sim/cli/commands.hpp"
#include "tools/cli/program.hpp"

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

}  // namespace

int main(int argc, char** argv) {
  namespace sim = plans::sim::cli;
  const plans::cli::Program program{
      "plans-sim",
      kUsage,
      {
          {"scenarios", sim::run_scenarios, sim::scenarios_help},
          {"montecarlo", sim::run_montecarlo, sim::montecarlo_help},
          {"accuracy", sim::run_accuracy, sim::accuracy_help},
          {"record", sim::run_record, sim::record_help},
      }};
  return plans::cli::run_main(program, argc, argv);
}
