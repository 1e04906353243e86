// The whole daemon on real kernel interfaces (run inside User-Mode Linux by tests/uml/run-in-uml,
// or natively where the kernel has vcan): plansd on vcan0 and a pty, a drive recorded by plans-sim
// played into them in real time (canplayer for the CAN frames, the test for the receiver's
// sentences), corrupted frames and a flood on the bus, and a jump of the wall clock. The position
// from the API must agree with the recorded truth within the filter's own 3σ, the health counters
// must count every kind of bad frame, and navigation must go on through all of it.
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <pty.h>
#include <sys/ioctl.h>

#include <cmath>
#include <map>
#include <sstream>

#include "bridges/can/candump_log.hpp"
#include "daemon/core/replay.hpp"
#include "tests/system/plansd_process.hpp"

namespace plans::system_test {
namespace {

struct Truth {
  double lat, lon;
};
std::map<std::string, Truth> read_truth(const std::filesystem::path& p) {
  std::map<std::string, Truth> rows;
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string t, lat, lon;
    std::getline(s, t, ',');
    std::getline(s, lat, ',');
    std::getline(s, lon, ',');
    rows[t.substr(0, 19)] = {std::stod(lat), std::stod(lon)};
  }
  return rows;
}

// The API's position against the truth of its own second, in units of its own σ (per axis, worst).
double sigmas_off(const nlohmann::json& pos, const std::map<std::string, Truth>& truth, double* metres) {
  const auto it = truth.find(pos["time"].get<std::string>().substr(0, 19));
  if (it == truth.end()) return 1e9;
  const double n = (pos["lat_deg"].get<double>() - it->second.lat) * 111.2e3;
  const double e = (pos["lon_deg"].get<double>() - it->second.lon) * 111.3e3 * std::cos(it->second.lat * M_PI / 180);
  *metres = std::hypot(n, e);
  return std::max(std::abs(n) / pos["sigma"]["north_m"].get<double>(), std::abs(e) / pos["sigma"]["east_m"].get<double>());
}

// A raw CAN socket on vcan0 that sends frames at their recorded times on the steady clock.
class SteadySender {
 public:
  SteadySender() {
    fd_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    ifreq ifr{};
    std::snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "vcan0");
    ::ioctl(fd_, SIOCGIFINDEX, &ifr);
    sockaddr_can a{};
    a.can_family = AF_CAN;
    a.can_ifindex = ifr.ifr_ifindex;
    ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
  }
  ~SteadySender() { ::close(fd_); }
  void send(const can::RawFrame& f) const {
    can_frame c{};
    c.can_id = f.id;
    c.len = f.len;
    std::copy(f.data.begin(), f.data.begin() + f.len, c.data);
    (void)!::write(fd_, &c, sizeof c);
  }

 private:
  int fd_ = -1;
};

TEST(PlansdOnVcan, NavigatesFromRealFramesThroughCorruptionAFloodAndAWallClockJump) {
  if (::system("ip link show vcan0 > /dev/null 2>&1") != 0) GTEST_SKIP() << "no vcan0 (run through tests/uml/run-in-uml)";
  const auto dir = temp_dir("vcan");
  constexpr double kSeconds = 75;
  auto rec = run({PLANS_SIM, "record", "--scenario", "gnss-windows-gc-65n", "--hours", std::to_string(kSeconds / 3600),
                  "--out", (dir / "s").string(), "--seed", "3"});
  ASSERT_EQ(rec.status, 0) << rec.output;

  int master = -1, slave = -1;
  char name[256];
  ASSERT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
  ::fcntl(master, F_SETFD, FD_CLOEXEC);
  ::fcntl(slave, F_SETFD, FD_CLOEXEC);
  const int port = free_port();
  write_file(dir / "plansd.toml", read_text(dir / "s" / "session.toml") + "[can]\ninterface = \"vcan0\"\n[receiver]\ndevice = \"" +
                                      std::string(name) + "\"\n[api]\nlisten = \"127.0.0.1:" + std::to_string(port) + "\"\n[storage]\ndatabase = \"" + (dir / "plans.db").string() + "\"\n");
  Plansd d(PLANSD, {"--config", (dir / "plansd.toml").string()});
  ASSERT_TRUE(d.wait_for("CAN vcan0 up")) << d.log();
  ASSERT_TRUE(d.wait_for("plansd started")) << d.log();

  // The receiver's sentences at their recorded pace, from the same start as canplayer.
  std::vector<daemon::NmeaLogLine> lines;
  {
    std::ifstream in(dir / "s" / "nmea.log");
    for (std::string l; std::getline(in, l);) {
      if (auto p = daemon::parse_nmea_log_line(l)) lines.push_back(*p);
    }
  }
  ASSERT_FALSE(lines.empty());
  // The first 35 s through can-utils' canplayer; the rest from this test on the steady clock, because
  // canplayer paces itself by the wall clock, which jumps later (it would burst).
  constexpr double kCanplayer_s = 35;
  std::vector<can::LogRecord> rest;
  {
    std::ifstream in(dir / "s" / "can.log");
    std::ofstream first(dir / "first.log");
    std::optional<can::LogTime> t0;
    for (std::string l; std::getline(in, l);) {
      const auto r = can::parse_candump_line(l);
      if (!r.ok()) continue;
      if (!t0) t0 = r.record().time;
      if (r.record().time - *t0 < std::chrono::duration<double>(kCanplayer_s)) {
        first << l << "\n";
      } else {
        rest.push_back(r.record());
      }
    }
  }
  ASSERT_FALSE(rest.empty());
  const auto can_t0 = lines.front().time.time_since_epoch();
  const auto start = std::chrono::steady_clock::now();
  std::jthread player([&] {
    run({"canplayer", "-I", (dir / "first.log").string(), "vcan0=can0"});
    const SteadySender sender;
    for (const auto& r : rest) {
      std::this_thread::sleep_until(start + (r.time.time_since_epoch() - can_t0));
      sender.send(r.frame);
    }
  });
  std::jthread receiver([&](std::stop_token stop) {
    const auto t0 = lines.front().time;
    for (const auto& l : lines) {
      if (stop.stop_requested()) return;
      std::this_thread::sleep_until(start + (l.time - t0));
      const std::string s = l.sentence + "\r\n";
      (void)!::write(master, s.data(), s.size());
    }
  });
  const auto truth = read_truth(dir / "s" / "truth.csv");

  // 25 s in: corrupted frames and a flood of unknown IDs while the drive goes on.
  std::this_thread::sleep_until(start + std::chrono::seconds(25));
  EXPECT_EQ(run({"cansend", "vcan0", "300#0011223344556677"}).status, 0);  // bad CRC on the odometer's ID
  EXPECT_EQ(run({"cansend", "vcan0", "301#0011"}).status, 0);              // the gyro's ID, wrong length
  EXPECT_EQ(run({"cansend", "vcan0", "305#0011223344556677"}).status, 0);  // baro, bad CRC
  EXPECT_EQ(run({"cangen", "vcan0", "-I", "7FF", "-L", "8", "-g", "0", "-n", "3000"}).status, 0);  // unknown ID
  // 40 s in: the wall clock jumps two hours ahead (the guest's own clock: this is UML's kernel).
  std::this_thread::sleep_until(start + std::chrono::seconds(40));
  const bool jumped = run({"date", "-s", "+2 hours"}).status == 0;

  std::this_thread::sleep_until(start + std::chrono::duration<double>(kSeconds - 2));
  const auto pos = get_json(port, "/api/v1/position");
  const auto health = get_json(port, "/api/v1/health");
  receiver.request_stop();
  player.join();
  if (jumped) run({"date", "-s", "-2 hours"});
  ASSERT_TRUE(pos && health) << d.log();
  double metres = 0;
  const double off = sigmas_off(*pos, truth, &metres);
  std::printf("position %s: %.1f m from the truth, %.2f sigma; health %s\n", (*pos)["time"].get<std::string>().c_str(),
              metres, off, health->dump().c_str());
  EXPECT_LT(off, 3.0);
  // The solution's time is the receiver's, undisturbed by the wall clock's jump.
  EXPECT_EQ((*pos)["time"].get<std::string>().substr(0, 15), "2026-07-02T00:0");
  const auto& s = (*health)["sensors"];
  EXPECT_GE(s["odometer"]["errors"].get<int>(), 1);
  EXPECT_GE(s["gyro"]["errors"].get<int>(), 1);
  EXPECT_GE(s["baro"]["errors"].get<int>(), 1);
  EXPECT_GT(s["odometer"]["frames"].get<int>(), static_cast<int>(4 * (kSeconds - 8)));
  EXPECT_NEAR(s["odometer"]["rate_hz"].get<double>(), 4.0, 0.5);
  EXPECT_LT(s["odometer"]["last_age_s"].get<double>(), 1.0);
  EXPECT_GT(s["receiver"]["frames"].get<int>(), static_cast<int>(kSeconds - 10));
  // The CAN link's own view: up, opened once, and the kernel's drop counter is reported.
  const auto& can = (*health)["links"]["can"];
  EXPECT_EQ(can["state"], "up") << can.dump();
  EXPECT_EQ(can["connects"], 1) << can.dump();
  EXPECT_TRUE(can["kernel_drops"].is_number_unsigned()) << can.dump();
  EXPECT_EQ((*health)["links"]["receiver"]["state"], "connected");
  // The GNSS fixes were fused, and the last velocity agreed with the DR's: the live timing is right
  // (the first velocity, 0.25 s after the start, meets a DR that has no speed yet and is gated out,
  // as it is in a replay of the same session).
  const auto& f = (*health)["fusion"];
  EXPECT_GE(f["gnss_position"]["accepted"].get<int>(), 4);
  EXPECT_GE(f["gnss_velocity"]["accepted"].get<int>(), 4) << f.dump();
  EXPECT_LT(f["gnss_velocity"]["last_test_ratio"].get<double>(), 1.0) << f.dump();
  EXPECT_EQ(d.stop(SIGTERM), 0) << d.log();
  ::close(master);
  ::close(slave);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace plans::system_test
