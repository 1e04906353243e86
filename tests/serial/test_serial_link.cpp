// SerialLink against real ptys: bytes in order, lines out whole, hang-ups survived, devices that
// come back (a symlink repointed, as udev does for a re-enumerated USB receiver) picked up again.
#include <gtest/gtest.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "bridges/serial/serial_link.hpp"
#include "tests/serial/pty_pair.hpp"

namespace plans::serial {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;
using testing::eventually;
using testing::kTimeout;
using testing::PtyPair;
using testing::Recorder;

LinkConfig config_for(const std::string& device, std::uint32_t baud = 9600) {
  LinkConfig config;
  config.port.device = device;
  config.port.baud_bps = baud;
  // Short waits keep reconnection tests quick; tests that must not reopen use long ones.
  config.backoff = {milliseconds(10), milliseconds(100), 2.0};
  return config;
}

// A test-owned symlink, standing in for /dev/serial/by-id/usb-...
class Symlink {
 public:
  Symlink()
      : dir_(fs::temp_directory_path() /
             ("plans-serial-link-" + std::to_string(::getpid()) + "-" + std::to_string(++count_))) {
    fs::create_directories(dir_);
  }
  ~Symlink() {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  Symlink(const Symlink&) = delete;
  Symlink& operator=(const Symlink&) = delete;

  [[nodiscard]] std::string path() const { return (dir_ / "receiver").string(); }
  // Atomically, so the link never sees a half-made link.
  void point_at(const std::string& target) const {
    const fs::path tmp = dir_ / "receiver.new";
    fs::remove(tmp);
    fs::create_symlink(target, tmp);
    fs::rename(tmp, path());
  }
  void remove() const { fs::remove(path()); }

 private:
  static inline int count_ = 0;
  fs::path dir_;
};

TEST(SerialLink, DeliversBytesInOrderAcrossChunkBoundaries) {
  PtyPair pty;
  Recorder rec;
  LinkConfig config = config_for(pty.slave_path());
  config.read_buffer_bytes = 7;  // forces many chunks, and sentences split across them
  SerialLink link(config, rec.bytes_handler(), rec.status_handler());
  link.start();
  ASSERT_TRUE(rec.wait_state(LinkState::connected));

  // Every byte value, in writes of uneven sizes.
  std::mt19937 rng(20240601);
  std::string sent;
  for (int i = 0; i < 12000; ++i) sent.push_back(static_cast<char>(rng() & 0xFFU));
  const MonotonicClock::time_point before = MonotonicClock::now();
  for (std::size_t at = 0; at < sent.size();) {
    const std::size_t n = std::min<std::size_t>(1 + rng() % 700, sent.size() - at);
    pty.write_master(std::string_view(sent).substr(at, n));
    at += n;
  }
  ASSERT_TRUE(rec.wait_bytes(sent.size())) << rec.bytes().size() << " of " << sent.size();
  const MonotonicClock::time_point after = MonotonicClock::now();

  EXPECT_EQ(rec.bytes(), sent);
  const std::vector<std::size_t> chunks = rec.chunk_sizes();
  EXPECT_GE(chunks.size(), sent.size() / 7);
  for (const std::size_t c : chunks) EXPECT_TRUE(c >= 1 && c <= 7) << c;
  const std::vector<MonotonicClock::time_point> times = rec.times();
  for (std::size_t i = 0; i < times.size(); ++i) {
    EXPECT_GE(times[i], before);
    EXPECT_LE(times[i], after);
    if (i > 0) {
      EXPECT_GE(times[i], times[i - 1]);
    }
  }
  EXPECT_EQ(link.stats().bytes_in, sent.size());
  EXPECT_EQ(link.stats().connects, 1U);
  EXPECT_EQ(link.state(), LinkState::connected);
}

TEST(SerialLink, AppliesTheBaudAndRawMode) {
  PtyPair pty(/*raw=*/false);
  Recorder rec;
  SerialLink link(config_for(pty.slave_path(), 38400), rec.bytes_handler(), rec.status_handler());
  link.start();
  ASSERT_TRUE(rec.wait_state(LinkState::connected));
  termios tio{};
  ASSERT_EQ(::tcgetattr(pty.slave(), &tio), 0);
  EXPECT_EQ(::cfgetispeed(&tio), static_cast<speed_t>(B38400));
  EXPECT_EQ(::cfgetospeed(&tio), static_cast<speed_t>(B38400));
  EXPECT_EQ(tio.c_lflag & (ICANON | ECHO), 0U);
  EXPECT_EQ(tio.c_oflag & OPOST, 0U);
  EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
}

TEST(SerialLink, WriteLineReachesTheMasterWithOneCrLf) {
  PtyPair pty;
  Recorder rec;
  SerialLink link(config_for(pty.slave_path()), rec.bytes_handler(), rec.status_handler());
  link.start();
  ASSERT_TRUE(rec.wait_state(LinkState::connected));

  EXPECT_TRUE(link.write_line("$PPLVH,123519.00,1.25,-0.50,152.3*4A"));
  EXPECT_TRUE(link.write_line("$PPLVH,123520.00,1.26,-0.51,152.4*4B\r\n"));
  EXPECT_TRUE(link.write_line("$PPLVH,123521.00,1.27,-0.52,152.5*4C\n"));
  const std::string expected =
      "$PPLVH,123519.00,1.25,-0.50,152.3*4A\r\n"
      "$PPLVH,123520.00,1.26,-0.51,152.4*4B\r\n"
      "$PPLVH,123521.00,1.27,-0.52,152.5*4C\r\n";
  EXPECT_EQ(
      pty.read_master_until([&](const std::string& s) { return s.size() >= expected.size(); }),
      expected);
  ASSERT_TRUE(eventually([&] { return link.stats().lines_out == 3; }));
  EXPECT_EQ(link.stats().bytes_out, expected.size());
  EXPECT_EQ(link.stats().write_drops, 0U);
}

TEST(SerialLink, AHangUpIsReportedAsDisconnected) {
  PtyPair pty;
  Recorder rec;
  LinkConfig config = config_for(pty.slave_path());
  // No reopen during this test: the freed /dev/pts number may be handed to someone else's pty.
  config.backoff = {milliseconds(60'000), milliseconds(60'000), 1.0};
  SerialLink link(config, rec.bytes_handler(), rec.status_handler());
  link.start();
  ASSERT_TRUE(rec.wait_state(LinkState::connected));
  pty.write_master("$GPZDA,1*00\r\n");
  ASSERT_TRUE(rec.wait_bytes(13));

  pty.hang_up();
  ASSERT_TRUE(rec.wait_state(LinkState::disconnected));
  const LinkStatus lost = rec.statuses().back();
  EXPECT_EQ(lost.state, LinkState::disconnected);
  EXPECT_EQ(lost.device, config.port.device);
  EXPECT_TRUE(lost.reason.find("hang-up") != std::string::npos ||
              lost.reason.find("Input/output error") != std::string::npos)
      << lost.reason;
  EXPECT_EQ(lost.retry_in, milliseconds(60'000));
  EXPECT_EQ(link.state(), LinkState::disconnected);
  EXPECT_EQ(link.stats().read_errors, 1U);

  // stop() interrupts the 60 s wait at once.
  const auto t0 = std::chrono::steady_clock::now();
  link.stop();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, kTimeout);
  EXPECT_EQ(link.state(), LinkState::stopped);
  EXPECT_EQ(rec.statuses().back().state, LinkState::stopped);
  EXPECT_EQ(link.stats().reopens, 0U);
}

TEST(SerialLink, ReopensWhenARepointedSymlinkBringsTheDeviceBack) {
  PtyPair first;
  PtyPair second;  // opened now, so it cannot reuse the first one's /dev/pts number
  Symlink symlink;
  symlink.point_at(first.slave_path());

  Recorder rec;
  SerialLink link(config_for(symlink.path()), rec.bytes_handler(), rec.status_handler());
  link.start();
  ASSERT_TRUE(rec.wait_state(LinkState::connected));
  first.write_master("$GPGGA,first*00\r\n");
  ASSERT_TRUE(rec.wait_bytes(17));

  // Unplugged: udev removes the by-id link, the tty hangs up.
  symlink.remove();
  first.hang_up();
  ASSERT_TRUE(rec.wait_state(LinkState::disconnected));
  // The path is gone: reopening fails with ENOENT, and keeps trying.
  ASSERT_TRUE(rec.wait_statuses([](const std::vector<LinkStatus>& all) {
    std::size_t enoent = 0;
    for (const LinkStatus& s : all) enoent += s.error_number == ENOENT ? 1 : 0;
    return enoent >= 2;
  }));
  // Lines queued meanwhile wait for the device.
  EXPECT_TRUE(link.write_line("$PPLVH,000001.00,0.00,0.00,0.0*00"));

  // Plugged in again, as a different tty.
  symlink.point_at(second.slave_path());
  ASSERT_TRUE(rec.wait_state(LinkState::connected, 2));
  second.write_master("$GPGGA,second*00\r\n");
  ASSERT_TRUE(rec.wait_bytes(17 + 18));
  EXPECT_EQ(rec.bytes(), "$GPGGA,first*00\r\n$GPGGA,second*00\r\n");
  const std::string aiding = "$PPLVH,000001.00,0.00,0.00,0.0*00\r\n";
  EXPECT_EQ(
      second.read_master_until([&](const std::string& s) { return s.size() >= aiding.size(); }),
      aiding);

  const std::vector<LinkStatus> statuses = rec.statuses();
  bool saw_enoent_reason = false;
  std::uint64_t last_attempt = 0;
  for (const LinkStatus& s : statuses) {
    if (s.state == LinkState::disconnected && s.error_number == ENOENT) {
      saw_enoent_reason = s.reason.find(symlink.path()) != std::string::npos &&
                          s.reason.find("No such file or directory") != std::string::npos;
    }
    if (s.state == LinkState::reopening) {
      EXPECT_EQ(s.attempt, last_attempt + 1) << "attempts count up within one outage";
      last_attempt = s.attempt;
    }
  }
  EXPECT_TRUE(saw_enoent_reason);
  const LinkStats stats = link.stats();
  EXPECT_EQ(stats.connects, 2U);
  EXPECT_GE(stats.reopens, 3U);  // two that failed with ENOENT, one that succeeded
  EXPECT_EQ(stats.reopens, last_attempt);
  EXPECT_EQ(stats.read_errors, 1U);
  EXPECT_EQ(stats.bytes_in, 35U);
  EXPECT_EQ(link.state(), LinkState::connected);
}

TEST(SerialLink, AMissingDeviceIsReportedAndRetriedWithGrowingWaits) {
  Recorder rec;
  LinkConfig config = config_for("/nonexistent/ttyPLANS0");
  config.backoff = {milliseconds(5), milliseconds(20), 2.0};
  SerialLink link(config, rec.bytes_handler(), rec.status_handler());
  EXPECT_EQ(link.state(), LinkState::stopped);
  link.start();
  ASSERT_TRUE(rec.wait_state(LinkState::disconnected, 4));
  link.stop();

  const std::vector<LinkStatus> statuses = rec.statuses();
  std::vector<long> waits;
  for (const LinkStatus& s : statuses) {
    if (s.state != LinkState::disconnected) continue;
    EXPECT_EQ(s.error_number, ENOENT);
    EXPECT_NE(s.reason.find("'/nonexistent/ttyPLANS0'"), std::string::npos) << s.reason;
    EXPECT_NE(s.reason.find("No such file or directory"), std::string::npos) << s.reason;
    waits.push_back(static_cast<long>(s.retry_in.count()));
  }
  ASSERT_GE(waits.size(), 4U);
  EXPECT_EQ(std::vector<long>(waits.begin(), waits.begin() + 4),
            (std::vector<long>{5, 10, 20, 20}));
  EXPECT_EQ(statuses.front().state, LinkState::disconnected);  // the first open, not a reopen
  EXPECT_EQ(statuses.back().state, LinkState::stopped);
  EXPECT_EQ(link.stats().connects, 0U);
  EXPECT_EQ(link.stats().reopens, rec.count(LinkState::reopening));
  EXPECT_GE(link.stats().reopens, 3U);
}

std::string error_of(const LinkConfig& config) {
  try {
    SerialLink link(config, {});
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

TEST(SerialLink, BadSettingsAreRejectedAtConstruction) {
  LinkConfig config = config_for("/dev/ttyUSB0", 4801);
  EXPECT_THROW(SerialLink(config, {}), SerialError);
  EXPECT_NE(error_of(config).find("baud 4801 is not supported; expected one of 4800, 9600"),
            std::string::npos);

  config = config_for("");
  EXPECT_NE(error_of(config).find("path is empty"), std::string::npos);

  config = config_for("/dev/ttyUSB0");
  config.write_queue_lines = 0;
  EXPECT_NE(error_of(config).find("write_queue_lines must be >= 1"), std::string::npos);

  config = config_for("/dev/ttyUSB0");
  config.read_buffer_bytes = 0;
  EXPECT_NE(error_of(config).find("read_buffer_bytes must be >= 1"), std::string::npos);

  config = config_for("/dev/ttyUSB0");
  config.backoff.max = milliseconds(1);
  EXPECT_THROW(SerialLink(config, {}), std::invalid_argument);
  EXPECT_NE(error_of(config).find("serial backoff: max wait 1 ms is below the initial wait 10 ms"),
            std::string::npos);
}

TEST(SerialLink, AFullQueueDropsTheOldestLinesAndCountsThem) {
  PtyPair pty;
  Recorder rec;
  LinkConfig config = config_for(pty.slave_path());
  config.write_queue_lines = 4;
  SerialLink link(config, rec.bytes_handler(), rec.status_handler());
  // Not started yet: nothing leaves the queue.
  int kept = 0;
  for (int i = 1; i <= 10; ++i) kept += link.write_line("$L," + std::to_string(i)) ? 1 : 0;
  EXPECT_EQ(kept, 4);
  EXPECT_EQ(link.stats().write_drops, 6U);

  link.start();
  const std::string expected = "$L,7\r\n$L,8\r\n$L,9\r\n$L,10\r\n";
  EXPECT_EQ(
      pty.read_master_until([&](const std::string& s) { return s.size() >= expected.size(); }),
      expected);
  ASSERT_TRUE(eventually([&] { return link.stats().lines_out == 4; }));
}

// "$L00042,xxx...x": 1000 bytes before the CR LF, numbered so order and loss are visible.
std::string numbered_line(int i) {
  char number[8];
  std::snprintf(number, sizeof number, "%05d", i);
  return std::string("$L") + number + "," + std::string(992, 'x');
}
constexpr std::size_t kFramedLineBytes = 1002;

struct ParsedLines {
  std::vector<int> numbers;  // of the whole lines, in order
  std::string fragment;      // a trailing start of a line without its end
  std::string problem;       // empty when the text is whole lines (plus at most the fragment)
};

ParsedLines parse_numbered_lines(const std::string& text) {
  ParsedLines parsed;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = text.find("\r\n", at);
    if (end == std::string::npos) {
      parsed.fragment = text.substr(at);
      if (parsed.fragment.rfind("$L", 0) != 0 || parsed.fragment.size() >= kFramedLineBytes) {
        parsed.problem = "trailing bytes at " + std::to_string(at) + " are not a line's start";
      }
      return parsed;
    }
    const std::string line = text.substr(at, end - at);
    const int number =
        line.size() > 7 && line.rfind("$L", 0) == 0 ? std::stoi(line.substr(2, 5)) : -1;
    if (number < 0 || line != numbered_line(number)) {
      parsed.problem = "torn line at byte " + std::to_string(at) + ": " + line.substr(0, 20);
      return parsed;
    }
    if (!parsed.numbers.empty() && number <= parsed.numbers.back()) {
      parsed.problem = "line " + std::to_string(number) + " out of order";
      return parsed;
    }
    parsed.numbers.push_back(number);
    at = end + 2;
  }
  return parsed;
}

TEST(SerialLink, AStalledReaderOverflowsTheQueueButEveryWrittenLineIsWhole) {
  PtyPair pty;
  Recorder rec;
  LinkConfig config = config_for(pty.slave_path());
  config.write_queue_lines = 8;
  SerialLink link(config, rec.bytes_handler(), rec.status_handler());
  link.start();
  ASSERT_TRUE(rec.wait_state(LinkState::connected));

  // 400 kB while nobody reads the master: far more than the pty (tens of kB) and the queue hold,
  // and 1002-byte lines do not fill the kernel's buffer evenly, so writes come up short and resume.
  constexpr int kLines = 400;
  for (int i = 0; i < kLines; ++i) link.write_line(numbered_line(i));

  // Now drain the master until every line is accounted for: written in full, or dropped.
  std::string received;
  ASSERT_TRUE(eventually(
      [&] {
        received += pty.read_master_for(milliseconds(5));
        const LinkStats s = link.stats();
        return s.lines_out + s.write_drops == kLines && received.size() == s.bytes_out;
      },
      std::chrono::seconds(20)));

  const LinkStats stats = link.stats();
  EXPECT_GT(stats.write_drops, 0U);
  EXPECT_GT(stats.lines_out, 0U);
  EXPECT_EQ(stats.bytes_out, stats.lines_out * kFramedLineBytes);
  const ParsedLines parsed = parse_numbered_lines(received);
  EXPECT_EQ(parsed.problem, "");
  EXPECT_TRUE(parsed.fragment.empty()) << parsed.fragment.size() << " bytes left over";
  EXPECT_EQ(parsed.numbers.size(), stats.lines_out);
  ASSERT_FALSE(parsed.numbers.empty());
  EXPECT_EQ(parsed.numbers.back(), kLines - 1);  // drop-oldest: the newest line always gets through
}

TEST(SerialLink, ALineCutOffByAStopIsNotFinishedOnTheNextDevice) {
  PtyPair first;
  PtyPair second;
  Symlink symlink;
  symlink.point_at(first.slave_path());
  Recorder rec;
  SerialLink link(config_for(symlink.path()), rec.bytes_handler(), rec.status_handler());
  link.start();
  ASSERT_TRUE(rec.wait_state(LinkState::connected));

  // A line far larger than the pty's buffer: with nobody reading, only its start gets out.
  const std::string big = "$BIG," + std::string(1'000'000, 'y');
  link.write_line(big);
  ASSERT_TRUE(eventually([&] { return link.stats().bytes_out > 0; }));
  for (int i = 0; i < 3; ++i) link.write_line(numbered_line(i));
  link.stop();

  const LinkStats at_stop = link.stats();
  ASSERT_LT(at_stop.bytes_out, big.size());
  EXPECT_EQ(at_stop.lines_out, 0U);
  EXPECT_EQ(at_stop.write_drops, 1U);  // the cut-off line
  const std::string on_first =
      first.read_master_until([&](const std::string& s) { return s.size() >= at_stop.bytes_out; });
  EXPECT_TRUE(on_first == big.substr(0, at_stop.bytes_out));  // (no megabyte diff on failure)

  // The receiver is swapped while the link is stopped; the waiting lines go to the new one whole,
  // without the rest of the cut-off line in front of them.
  symlink.point_at(second.slave_path());
  link.start();
  const std::string on_second = second.read_master_until(
      [&](const std::string& s) { return s.size() >= 3 * kFramedLineBytes; });
  const ParsedLines lines = parse_numbered_lines(on_second);
  EXPECT_EQ(lines.problem, "");
  EXPECT_TRUE(lines.fragment.empty()) << lines.fragment.size() << " bytes left over";
  EXPECT_EQ(lines.numbers, (std::vector<int>{0, 1, 2}));
  ASSERT_TRUE(eventually([&] { return link.stats().lines_out == 3; }));
  EXPECT_EQ(link.stats().bytes_out, at_stop.bytes_out + 3 * kFramedLineBytes);
}

TEST(SerialLink, AHangUpInTheMiddleOfALineDropsTheRestOfIt) {
  PtyPair first;
  PtyPair second;
  Symlink symlink;
  symlink.point_at(first.slave_path());
  Recorder rec;
  SerialLink link(config_for(symlink.path()), rec.bytes_handler(), rec.status_handler());
  link.start();
  ASSERT_TRUE(rec.wait_state(LinkState::connected));

  const std::string big = "$BIG," + std::string(1'000'000, 'y');
  link.write_line(big);
  ASSERT_TRUE(eventually([&] { return link.stats().bytes_out > 0; }));
  for (int i = 0; i < 3; ++i) link.write_line(numbered_line(i));

  symlink.remove();
  first.hang_up();
  ASSERT_TRUE(rec.wait_state(LinkState::disconnected));
  symlink.point_at(second.slave_path());
  ASSERT_TRUE(rec.wait_state(LinkState::connected, 2));

  const std::string on_second = second.read_master_until(
      [&](const std::string& s) { return s.size() >= 3 * kFramedLineBytes; });
  const ParsedLines lines = parse_numbered_lines(on_second);
  EXPECT_EQ(lines.problem, "");
  EXPECT_TRUE(lines.fragment.empty()) << lines.fragment.size() << " bytes left over";
  EXPECT_EQ(lines.numbers, (std::vector<int>{0, 1, 2}));
  ASSERT_TRUE(eventually([&] { return link.stats().lines_out == 3; }));
  const LinkStats stats = link.stats();
  EXPECT_EQ(stats.write_drops, 1U);
  // Whichever the loop met first: the write's EIO or the read side's hang-up.
  EXPECT_EQ(stats.read_errors + stats.write_errors, 1U);
}

TEST(SerialLink, StopAndStartAgain) {
  PtyPair pty;
  Recorder rec;
  SerialLink link(config_for(pty.slave_path()), rec.bytes_handler(), rec.status_handler());
  link.stop();  // not running: nothing to do
  EXPECT_FALSE(link.running());
  link.start();
  link.start();  // already running: nothing to do
  ASSERT_TRUE(rec.wait_state(LinkState::connected));
  link.stop();
  EXPECT_FALSE(link.running());
  EXPECT_EQ(link.state(), LinkState::stopped);

  link.start();
  ASSERT_TRUE(rec.wait_state(LinkState::connected, 2));
  pty.write_master("again");
  ASSERT_TRUE(rec.wait_bytes(5));
  EXPECT_EQ(rec.bytes(), "again");
  EXPECT_EQ(link.stats().connects, 2U);
  EXPECT_EQ(link.stats().reopens, 0U);
}

}  // namespace
}  // namespace plans::serial
