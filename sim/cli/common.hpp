// What plans-sim's commands share: option parsing of scenarios and integers, JSON and CSV output.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "sim/monte_carlo.hpp"
#include "tools/cli/args.hpp"

namespace plans::sim::cli {

// --scenario NAME, which must be one of all_scenarios() (UsageError listing them otherwise).
Scenario scenario_option(const plans::cli::Options& opt);
// An integer option within [lo, hi], or fallback when absent.
double integer_option(const plans::cli::Options& opt, const std::string& name, double lo, double hi,
                      double fallback);

nlohmann::ordered_json scenario_json(const Scenario& s);
nlohmann::ordered_json summary_json(const Scenario& s, const MonteCarloOptions& mc, const MonteCarloResult& r);
void print_summary_table(std::ostream& out, const Scenario& s, const MonteCarloOptions& mc,
                         const MonteCarloResult& r);
// One row a sample: t_s and every SeriesPoint field. Throws std::runtime_error naming the file.
void write_series_csv(const std::string& path, const std::vector<SeriesPoint>& series);

}  // namespace plans::sim::cli
