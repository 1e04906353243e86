// plansd's log (syslog priority prefixes on every line, a threshold that can change while others
// log) and the session recorder's move to another directory (SIGHUP).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "daemon/core/log.hpp"
#include "daemon/core/recorder.hpp"

namespace plans::daemon {
namespace {

TEST(Logger, PrefixesEveryLineOfAMessageWithItsPriority) {
  std::ostringstream out;
  Logger log(out, Level::info);
  log.err("config.toml:2:1: api.listen: expected a string\nconfig.toml:5:1: unknown key 'lisen'\n");
  log.notice("one line");
  EXPECT_EQ(out.str(), "<3>config.toml:2:1: api.listen: expected a string\n<3>config.toml:5:1: unknown key 'lisen'\n"
                       "<5>one line\n");
}

TEST(Logger, TheThresholdCanChangeWhileOtherThreadsLog) {
  std::ostringstream out;
  Logger log(out, Level::notice);
  log.info("hidden");
  std::thread other([&] {
    for (int i = 0; i < 1000; ++i) log.warning("w");
  });
  log.set_threshold(Level::debug);
  other.join();
  log.debug("shown");
  EXPECT_EQ(out.str().find("hidden"), std::string::npos);
  EXPECT_NE(out.str().find("<7>shown\n"), std::string::npos);
  EXPECT_EQ(log.threshold(), Level::debug);
}

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SessionRecorder, MovesToAnotherDirectoryAndKeepsTheOldOneIfTheNewCannotBeOpened) {
  const auto dir = std::filesystem::temp_directory_path() / ("plans-recorder-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  SessionRecorder r(dir / "a");
  r.nmea(std::chrono::microseconds(1'733'000'000'250'000), "$GPGGA,1*00");
  r.move_to(dir / "b");
  EXPECT_EQ(r.dir(), dir / "b");
  r.nmea(std::chrono::microseconds(1'733'000'001'250'000), "$GPGGA,2*00");
  // A path under a regular file cannot be a directory: refused, and the recording stays in b.
  std::ofstream(dir / "file") << "x";
  EXPECT_THROW(r.move_to(dir / "file" / "c"), std::runtime_error);
  EXPECT_EQ(r.dir(), dir / "b");
  r.nmea(std::chrono::microseconds(1'733'000'002'250'000), "$GPGGA,3*00");
  EXPECT_EQ(read(dir / "a" / "nmea.log"), "(1733000000.250000) $GPGGA,1*00\n");
  EXPECT_EQ(read(dir / "b" / "nmea.log"), "(1733000001.250000) $GPGGA,2*00\n(1733000002.250000) $GPGGA,3*00\n");
  EXPECT_TRUE(std::filesystem::exists(dir / "b" / "can.log"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace plans::daemon
