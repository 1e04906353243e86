// The command table of a PLANS command-line program ("plansctl COMMAND [OPTIONS]", "plans-sim
// COMMAND [OPTIONS]"): finding the command, --help, and turning what a command throws into a
// message and an exit status, the same way in every program.
//
//   program                     → the program's usage on standard error, exit 2
//   program --help | -h | help  → the usage on standard output, exit 0
//   program COMMAND … --help …  → the command's help on standard output, exit 0 (-h too, anywhere)
//   program COMMAND …           → the command's exit status; a UsageError it throws is reported as
//                                 "program COMMAND: what\n(see 'program COMMAND --help')", exit 2;
//                                 any other std::exception as "program COMMAND: what", exit 1
//   program UNKNOWN             → "program: unknown command 'UNKNOWN'" and the usage, exit 2
#pragma once

#include <functional>
#include <iosfwd>
#include <span>
#include <string>
#include <vector>

namespace plans::cli {

inline constexpr int kExitOk = 0;      // done
inline constexpr int kExitFailed = 1;  // failed (a file missing, a server unreachable, …)
inline constexpr int kExitUsage = 2;   // bad usage (UsageError)

// The streams a command reads and writes: the process's standard streams, or string streams in a
// test.
struct Io {
  std::istream& in;
  std::ostream& out;
  std::ostream& err;
};

struct Command {
  // args: what follows the command name. Returns the exit status; throws UsageError for bad usage.
  using Run = std::function<int(std::span<const std::string> args, const Io& io)>;
  // Most commands only write to standard output.
  using RunWithOutput = int (*)(std::span<const std::string> args, std::ostream& out);

  Command(std::string name, Run run, std::string help);
  Command(std::string name, RunWithOutput run, std::string help);

  std::string name;
  Run run;
  std::string help;  // printed as it is for COMMAND --help
};

struct Program {
  std::string name;   // "plansctl": the start of every message
  std::string usage;  // printed as it is for --help, and after a missing or unknown command
  std::vector<Command> commands;
};

// args: argv without the program name.
int dispatch(const Program& program, std::span<const std::string> args, const Io& io);
// dispatch() on argv[1..argc) with std::cin, std::cout and std::cerr: the body of main().
int run_main(const Program& program, int argc, char** argv);

}  // namespace plans::cli
