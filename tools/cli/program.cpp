#include "tools/cli/program.hpp"

#include <exception>
#include <iostream>
#include <utility>

#include "tools/cli/args.hpp"

namespace plans::cli {

namespace {

bool asks_for_help(const std::string& arg) { return arg == "--help" || arg == "-h"; }

}  // namespace

Command::Command(std::string name_, Run run_, std::string help_)
    : name(std::move(name_)), run(std::move(run_)), help(std::move(help_)) {}

Command::Command(std::string name_, RunWithOutput run_, std::string help_)
    : Command(
          std::move(name_),
          [run_](std::span<const std::string> args, const Io& io) { return run_(args, io.out); },
          std::move(help_)) {}

int dispatch(const Program& program, std::span<const std::string> args, const Io& io) {
  if (args.empty() || asks_for_help(args[0]) || args[0] == "help") {
    (args.empty() ? io.err : io.out) << program.usage;
    return args.empty() ? kExitUsage : kExitOk;
  }
  for (const Command& c : program.commands) {
    if (args[0] != c.name) continue;
    const std::span<const std::string> rest = args.subspan(1);
    for (const auto& a : rest) {
      if (asks_for_help(a)) {
        io.out << c.help;
        return kExitOk;
      }
    }
    try {
      return c.run(rest, io);
    } catch (const UsageError& e) {
      io.err << program.name << " " << c.name << ": " << e.what() << "\n(see '" << program.name
             << " " << c.name << " --help')\n";
      return kExitUsage;
    } catch (const std::exception& e) {
      io.err << program.name << " " << c.name << ": " << e.what() << "\n";
      return kExitFailed;
    }
  }
  io.err << program.name << ": unknown command '" << args[0] << "'\n\n" << program.usage;
  return kExitUsage;
}

int run_main(const Program& program, int argc, char** argv) {
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
  return dispatch(program, args, Io{std::cin, std::cout, std::cerr});
}

}  // namespace plans::cli
