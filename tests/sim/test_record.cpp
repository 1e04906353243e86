// plans-sim record as a process: the command line's refusals and what it writes (the recorder itself:
// test_record_recorder.cpp and test_record_session.cpp). tests/CMakeLists.txt makes this program
// depend on plans-sim.
#include "sim/record.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/sim/test_record_fixtures.hpp"

namespace plans::sim {
namespace {

namespace fs = std::filesystem;
using test::TempDir;
using test::lines_of;
using test::slurp;

struct Process {
  int status = -1;
  std::string out, err;
};

Process plans_sim(const std::vector<std::string>& args, const fs::path& scratch) {
  const fs::path exe = fs::path(PLANS_BINARY_DIR) / "plans-sim";
  std::string cmd = "'" + exe.string() + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += " >'" + (scratch / "stdout").string() + "' 2>'" + (scratch / "stderr").string() + "' </dev/null";
  const int rc = std::system(cmd.c_str());
  Process p;
  p.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  p.out = slurp(scratch / "stdout");
  p.err = slurp(scratch / "stderr");
  return p;
}

class RecordCli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(fs::path(PLANS_BINARY_DIR) / "plans-sim"))
        << "build the plans-sim target first: this test runs the program";
  }
  TempDir scratch_{"cli"};
};

TEST_F(RecordCli, RefusesAMissingOut) {
  const auto p = plans_sim({"record", "--scenario", "paper-gc-65n", "--hours", "0.01"}, scratch_.path);
  EXPECT_EQ(p.status, 2) << p.err;
  EXPECT_NE(p.err.find("--out is required"), std::string::npos) << p.err;
  EXPECT_TRUE(p.out.empty());
}

TEST_F(RecordCli, RefusesAnUnknownScenarioAndWritesNothing) {
  const auto out = scratch_.path / "session";
  const auto p = plans_sim({"record", "--scenario", "paper-gc-66n", "--hours", "0.01", "--out", out.string()},
                           scratch_.path);
  EXPECT_EQ(p.status, 2);
  EXPECT_NE(p.err.find("unknown scenario 'paper-gc-66n'"), std::string::npos) << p.err;
  EXPECT_NE(p.err.find("paper-gc-65n"), std::string::npos) << "the known scenarios are listed: " << p.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(RecordCli, RefusesHoursOutOfRange) {
  const auto out = scratch_.path / "session";
  for (const char* h : {"0", "240.5", "ten"}) {
    const auto p =
        plans_sim({"record", "--scenario", "paper-gc-65n", "--hours", h, "--out", out.string()}, scratch_.path);
    EXPECT_EQ(p.status, 2) << h;
    EXPECT_NE(p.err.find("--hours"), std::string::npos) << p.err;
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(RecordCli, RefusesADirectoryWithCanLogUnlessForced) {
  const auto out = scratch_.path / "session";
  fs::create_directories(out);
  { std::ofstream(out / "can.log") << "(0000000001.000000) can0 123#\n"; }
  const auto p = plans_sim({"record", "--scenario", "paper-gc-65n", "--hours", "0.01", "--out", out.string()},
                           scratch_.path);
  EXPECT_EQ(p.status, 2);
  EXPECT_NE(p.err.find("already holds can.log"), std::string::npos) << p.err;
  EXPECT_NE(p.err.find("--force"), std::string::npos) << p.err;
  EXPECT_EQ(slurp(out / "can.log"), "(0000000001.000000) can0 123#\n");
  EXPECT_FALSE(fs::exists(out / "nmea.log"));

  const auto forced = plans_sim(
      {"record", "--scenario", "paper-gc-65n", "--hours", "0.01", "--out", out.string(), "--force", "--seed", "5"},
      scratch_.path);
  ASSERT_EQ(forced.status, 0) << forced.err;
  // 36 s: 144 odometer + 144 gyro + 36 flux-valve + 3 baro frames; 36 ZDA; no GNSS in a paper scenario.
  EXPECT_NE(forced.out.find("327 CAN frames, 36 NMEA sentences, 0 Transit-type fixes"), std::string::npos)
      << forced.out;
  EXPECT_EQ(lines_of(out / "can.log").size(), 327u);
  EXPECT_EQ(slurp(out / "session.toml").rfind("# plans-sim record: scenario paper-gc-65n, seed 5, 0.01 h\n", 0), 0u);
}

TEST_F(RecordCli, CreatesAMissingOutDirectory) {
  const auto out = scratch_.path / "a" / "b";
  const auto p = plans_sim({"record", "--scenario", "paper-dg-65n", "--hours", "0.01", "--out", out.string()},
                           scratch_.path);
  ASSERT_EQ(p.status, 0) << p.err;
  for (const char* f : {"can.log", "nmea.log", "truth.csv", "session.toml"}) EXPECT_TRUE(fs::exists(out / f)) << f;
}

}  // namespace
}  // namespace plans::sim
