// plans-sim scenarios and plans-sim montecarlo.
#include <cstdio>
#include <iomanip>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "sim/cli/commands.hpp"
#include "sim/cli/common.hpp"
#include "sim/monte_carlo.hpp"
#include "tools/cli/args.hpp"

namespace plans::sim::cli {

using plans::cli::Options;

const char* const scenarios_help = R"(usage: plans-sim scenarios [--json]

Lists the scenarios: name and what it simulates. The four "paper-" scenarios are the report's §7
(its table is the accuracy bar); the others are today's conditions.
  --json   a JSON array of {"name", "summary", "gyro_mode", "epoch", "magnetic_model", "transit",
           "gnss", "report"}
)";

const char* const montecarlo_help = R"(usage: plans-sim montecarlo --scenario NAME [--runs N] [--hours H] [--seed S]
                            [--threads T] [--series FILE] [--json]

Seeded Monte Carlo of one scenario: run r uses seed S + r, so the same seed gives the same numbers.
  --scenario NAME  one of 'plans-sim scenarios'
  --runs N         runs, 1..1000 (default 20, as the report)
  --hours H        simulated hours per run, 0.1..240 (default 24)
  --seed S         first seed, 0..2^53 (default 1)
  --threads T      worker threads, 1..64 (default: one per core; the result does not depend on it)
  --series FILE    also write the RMS-over-runs time series as CSV (one row a minute)
  --json           print {"scenario", "runs", "hours", "seed", "rms": {"plans_position_m",
                   "fix_position_m", "dr_position_m", "plans_heading_deg", "gyro_heading_deg",
                   "flux_heading_deg", "smoothed_position_m", "smoothed_heading_deg"},
                   "containment95", "nees", "fix_interval_min", "wall_s", "samples",
                   "smoothed": {"containment95", "nees", "samples", "larger_than_filter"}}
RMS is over every run and every minute. fix_position_m is the report's "Transit position": the
fixes dead-reckoned between fixes with the filter's velocity (from the first fix on).
containment95 is the fraction of samples whose truth lies inside the filter's 95 % ellipse (0.95
is honest); nees the mean position NEES (2 is honest). smoothed_* are the fixed-interval (RTS)
smoother's over each whole run, at the same samples (docs/smoother.md); its containment95 and
NEES likewise, and larger_than_filter the samples where its position variance exceeds the filter's.
)";

int run_scenarios(std::span<const std::string> args, std::ostream& out) {
  const Options opt(args, {}, {"json"});
  opt.max_positional(0);
  const auto all = all_scenarios();
  if (opt.flag("json")) {
    nlohmann::ordered_json j = nlohmann::ordered_json::array();
    for (const auto& s : all) j.push_back(scenario_json(s));
    out << j.dump(2) << "\n";
    return 0;
  }
  for (const auto& s : all) out << std::left << std::setw(22) << s.name << s.summary << "\n";
  return 0;
}

int run_montecarlo(std::span<const std::string> args, std::ostream& out) {
  const Options opt(args, {"scenario", "runs", "hours", "seed", "threads", "series"}, {"json"});
  opt.max_positional(0);
  const Scenario s = scenario_option(opt);
  MonteCarloOptions mc;
  mc.runs = static_cast<int>(integer_option(opt, "runs", 1, 1000, 20));
  mc.hours = opt.has("hours") ? opt.number("hours", 0.1, 240) : 24.0;
  mc.seed = static_cast<std::uint64_t>(integer_option(opt, "seed", 0, 9007199254740992.0, 1));
  mc.threads = static_cast<int>(integer_option(opt, "threads", 1, 64, 0));
  const SensorModel sensors = sensor_model(s);
  const auto env = Environment::load(s);
  const auto r = monte_carlo(s, sensors, env, mc);
  if (const auto path = opt.value("series")) write_series_csv(*path, r.series);
  if (opt.flag("json")) {
    out << summary_json(s, mc, r).dump(2) << "\n";
    return 0;
  }
  print_summary_table(out, s, mc, r);
  return 0;
}

}  // namespace plans::sim::cli
