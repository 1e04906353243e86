// plans-sim's commands. Each takes its arguments (after the command name) and the output stream,
// returns the exit status, and throws cli::UsageError for bad usage.
#pragma once

#include <ostream>
#include <span>
#include <string>

namespace plans::sim::cli {

int run_scenarios(std::span<const std::string> args, std::ostream& out);
int run_montecarlo(std::span<const std::string> args, std::ostream& out);
int run_accuracy(std::span<const std::string> args, std::ostream& out);
int run_record(std::span<const std::string> args, std::ostream& out);

extern const char* const scenarios_help;
extern const char* const montecarlo_help;
extern const char* const accuracy_help;
extern const char* const record_help;

}  // namespace plans::sim::cli
