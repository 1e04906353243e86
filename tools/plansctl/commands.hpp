// The plansctl subcommands. Each takes its arguments (after the subcommand name) and the streams to
// write to, and returns the process exit status: 0 done, 1 failed (e.g. a data file missing),
// 2 bad usage (cli::UsageError, reported by the caller).
#pragma once

#include <iosfwd>
#include <span>
#include <string>

namespace plans::cli {

int run_geomag(std::span<const std::string> args, std::ostream& out);
int run_convert(std::span<const std::string> args, std::ostream& out);

extern const char* const geomag_help;
extern const char* const convert_help;

}  // namespace plans::cli
