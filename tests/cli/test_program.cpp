// tools/cli/program: the command table's dispatch, --help, usage errors and exit status, with the
// streams of a test.
#include "tools/cli/program.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/cli/args.hpp"

namespace plans::cli {
namespace {

using Args = std::vector<std::string>;

constexpr const char* kUsage = "usage: demo COMMAND\n";

// A command that only writes to standard output: the RunWithOutput form.
int run_echo(std::span<const std::string> args, std::ostream& out) {
  out << "echo";
  for (const auto& a : args) out << " [" << a << "]";
  out << "\n";
  return 0;
}

Program demo() {
  return Program{"demo",
                 kUsage,
                 {
                     {"echo", run_echo, "echo help\n"},
                     {"cat",
                      [](std::span<const std::string>, const Io& io) {
                        io.out << io.in.rdbuf();
                        io.err << "cat done\n";
                        return 0;
                      },
                      "cat help\n"},
                     {"bad",
                      [](std::span<const std::string> args, const Io&) -> int {
                        const Options opt(args, {"lat"}, {});
                        return static_cast<int>(opt.number("lat", -90, 90));
                      },
                      "bad help\n"},
                     {"fail",
                      [](std::span<const std::string>, const Io& io) -> int {
                        io.out << "partial\n";
                        throw std::runtime_error("disk on fire");
                      },
                      "fail help\n"},
                 }};
}

struct Outcome {
  int status = -1;
  std::string out, err;
};

Outcome run(const Args& args, const std::string& input = "") {
  std::istringstream in(input);
  std::ostringstream out, err;
  Outcome o;
  o.status = dispatch(demo(), args, Io{in, out, err});
  o.out = out.str();
  o.err = err.str();
  return o;
}

TEST(CliProgram, NoCommandPrintsTheUsageOnStandardErrorAndExits2) {
  const Outcome o = run({});
  EXPECT_EQ(o.status, kExitUsage);
  EXPECT_EQ(o.err, kUsage);
  EXPECT_EQ(o.out, "");
}

TEST(CliProgram, HelpInEveryFormPrintsTheUsageOnStandardOutput) {
  for (const char* help : {"--help", "-h", "help"}) {
    const Outcome o = run({help});
    EXPECT_EQ(o.status, kExitOk) << help;
    EXPECT_EQ(o.out, kUsage) << help;
    EXPECT_EQ(o.err, "") << help;
  }
}

TEST(CliProgram, ACommandGetsTheArgumentsAfterItsName) {
  const Outcome o = run({"echo", "a b", "--x=1", "-"});
  EXPECT_EQ(o.status, kExitOk);
  EXPECT_EQ(o.out, "echo [a b] [--x=1] [-]\n");
  EXPECT_EQ(o.err, "");
}

TEST(CliProgram, HelpAnywhereAfterTheCommandPrintsItsHelpInsteadOfRunningIt) {
  for (const Args& args : {Args{"echo", "--help"}, Args{"echo", "a", "-h"}, Args{"fail", "x", "--help", "y"}}) {
    const Outcome o = run(args);
    EXPECT_EQ(o.status, kExitOk) << args[0];
    EXPECT_EQ(o.out, args[0] + " help\n");
    EXPECT_EQ(o.err, "");
  }
}

TEST(CliProgram, TheStreamsArePassedToTheCommand) {
  const Outcome o = run({"cat"}, "line 1\nline 2\n");
  EXPECT_EQ(o.status, kExitOk);
  EXPECT_EQ(o.out, "line 1\nline 2\n");
  EXPECT_EQ(o.err, "cat done\n");
}

TEST(CliProgram, TheCommandsExitStatusIsReturned) {
  const Outcome o = run({"bad", "--lat", "7"});
  EXPECT_EQ(o.status, 7);
  EXPECT_EQ(o.err, "");
}

TEST(CliProgram, AUsageErrorNamesProgramAndCommandAndPointsToTheHelp) {
  Outcome o = run({"bad", "--lat", "91"});
  EXPECT_EQ(o.status, kExitUsage);
  EXPECT_EQ(o.err, "demo bad: --lat: 91 is outside [-90, 90]\n(see 'demo bad --help')\n");
  EXPECT_EQ(o.out, "");
  o = run({"bad", "--lon", "1"});  // thrown by the parser itself
  EXPECT_EQ(o.status, kExitUsage);
  EXPECT_EQ(o.err, "demo bad: unknown option '--lon'\n(see 'demo bad --help')\n");
}

TEST(CliProgram, AnyOtherExceptionIsAFailureWithItsMessage) {
  const Outcome o = run({"fail"});
  EXPECT_EQ(o.status, kExitFailed);
  EXPECT_EQ(o.err, "demo fail: disk on fire\n");
  EXPECT_EQ(o.out, "partial\n");  // what the command wrote before it failed stays written
}

TEST(CliProgram, AnUnknownCommandIsNamedAndFollowedByTheUsage) {
  for (const char* name : {"frobnicate", "ech", "echo2", "--json", ""}) {
    const Outcome o = run({name});
    EXPECT_EQ(o.status, kExitUsage) << name;
    EXPECT_EQ(o.err, "demo: unknown command '" + std::string(name) + "'\n\n" + kUsage);
    EXPECT_EQ(o.out, "");
  }
}

TEST(CliProgram, RunMainTakesArgvAfterTheProgramName) {
  std::string arg0 = "/usr/bin/demo", arg1 = "echo", arg2 = "x";
  char* argv[] = {arg0.data(), arg1.data(), arg2.data(), nullptr};
  testing::internal::CaptureStdout();
  const int status = run_main(demo(), 3, argv);
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "echo [x]\n");
  EXPECT_EQ(status, kExitOk);

  testing::internal::CaptureStderr();
  EXPECT_EQ(run_main(demo(), 1, argv), kExitUsage);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), kUsage);
  testing::internal::CaptureStderr();
  EXPECT_EQ(run_main(demo(), 0, argv), kExitUsage);  // no argv[0] at all
  EXPECT_EQ(testing::internal::GetCapturedStderr(), kUsage);
}

}  // namespace
}  // namespace plans::cli
