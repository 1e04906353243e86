// plansd live with a serial receiver on a real pty (the host has no CAN: the CAN bridge is off):
// sentences at the real pace and in bursts, the aiding written back, the device unplugged and
// plugged in again, systemd's READY, SIGHUP and a graceful SIGTERM.
#include <sys/un.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "bridges/nmea/encoder.hpp"
#include "tests/api/socket_client.hpp"
#include "tests/system/plansd_process.hpp"
#include "tests/system/pty.hpp"

namespace plans::system_test {
namespace {

// A unix datagram socket standing in for systemd's $NOTIFY_SOCKET.
struct NotifySocket {
  int fd = -1;
  std::string path;
  explicit NotifySocket(std::string p) : path(std::move(p)) {
    fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::snprintf(a.sun_path, sizeof a.sun_path, "%s", path.c_str());
    ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  }
  ~NotifySocket() {
    ::close(fd);
    ::unlink(path.c_str());
  }
  std::string receive(std::chrono::milliseconds timeout) const {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return {};
    char buf[1024];
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  }
};

std::string cycle(double tod, double lat, double lon) {
  nmea::Zda z;
  z.time_of_day_s = tod, z.date = nmea::Date{2026, 12, 14};
  nmea::Gga g;
  g.time_of_day_s = tod, g.lat_deg = lat, g.lon_deg = lon, g.fix_quality = 1, g.satellites = 9, g.hdop = 1.0;
  g.alt_msl_m = 70.0, g.geoid_sep_m = 0.0;
  nmea::Rmc r;
  r.time_of_day_s = tod, r.valid = true, r.lat_deg = lat, r.lon_deg = lon, r.speed_mps = 0.0, r.track_deg = 0.0;
  r.date = nmea::Date{2026, 12, 14};
  return nmea::encode(z) + "\r\n" + nmea::encode(g) + "\r\n" + nmea::encode(r) + "\r\n";
}


TEST(PlansdLive, ServesTheReceiversFixesSurvivesUnpluggingAndStopsGracefully) {
  const auto dir = temp_dir("live");
  auto pty = std::make_unique<Pty>();
  const auto link = dir / "gps";
  std::filesystem::create_symlink(pty->slave_path, link);
  const int port = free_port();
  write_file(dir / "plansd.toml", "[can]\nenabled = false\n[receiver]\ndevice = \"" + link.string() +
                                      "\"\nbaud = 9600\n[api]\nlisten = \"127.0.0.1:" + std::to_string(port) +
                                      "\"\n[filter]\nmagnetic_model = \"wmm2025\"\n[storage]\ndatabase = \"" + (dir / "plans.db").string() + "\"\n");
  NotifySocket notify((dir / "notify").string());
  Plansd d(PLANSD, {"--config", (dir / "plansd.toml").string(), "--record", (dir / "rec").string()},
           {"NOTIFY_SOCKET=" + notify.path});
  ASSERT_TRUE(d.wait_for("plansd started")) << d.log();
  EXPECT_NE(notify.receive(std::chrono::seconds(5)).find("READY=1"), std::string::npos);

  // Before any input: no start position.
  auto h = wait_json(port, "/api/v1/health", [](const auto& j) { return j.contains("status"); });
  ASSERT_TRUE(h) << d.log();
  EXPECT_EQ((*h)["status"], "fault");

  // At the real pace: one receiver cycle a second for 4 s.
  double tod = 12 * 3600.0;
  for (int i = 0; i < 4; ++i, tod += 1.0) {
    pty->write(cycle(tod, 74.7, -95.0));
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
  auto pos = wait_json(port, "/api/v1/position", [](const auto& j) { return j["lat_deg"].is_number(); });
  ASSERT_TRUE(pos) << d.log();
  EXPECT_NEAR((*pos)["lat_deg"].get<double>(), 74.7, 1e-3);
  EXPECT_NEAR((*pos)["lon_deg"].get<double>(), -95.0, 1e-3);
  EXPECT_EQ((*pos)["time"].get<std::string>().substr(0, 13), "2026-12-14T12");
  // The aiding goes back to the receiver once a second.
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  const std::string aiding = pty->read_available();
  EXPECT_NE(aiding.find("$PPLVH,"), std::string::npos) << aiding;

  // A burst: 30 cycles at once (more than the pty holds), garbage between them, a bad checksum.
  std::string burst;
  for (int i = 0; i < 30; ++i, tod += 1.0) burst += cycle(tod, 74.7001, -95.0) + (i % 10 == 0 ? "\x01\x02junk" : "");
  burst += "$GPGGA,bad*00\r\n";
  const auto before = get_json(port, "/api/v1/health");
  ASSERT_TRUE(before) << d.log();
  const auto frames_before = (*before)["sensors"]["receiver"]["frames"].get<std::uint64_t>();
  const auto errors_before = (*before)["sensors"]["receiver"]["errors"].get<std::uint64_t>();
  pty->write(burst);
  EXPECT_TRUE(wait_json(port, "/api/v1/health", [&](const auto& j) {
    return j["sensors"]["receiver"]["frames"].template get<std::uint64_t>() >= frames_before + 90 &&
           j["sensors"]["receiver"]["errors"].template get<std::uint64_t>() >= errors_before + 1;
  })) << d.log() << get_json(port, "/api/v1/health")->dump();

  // Unplugged: the pty goes away; a new one appears under the same name.
  pty->close();
  ASSERT_TRUE(d.wait_for("receiver " + link.string() + ":")) << d.log();
  auto replugged = std::make_unique<Pty>();
  std::filesystem::remove(link);
  std::filesystem::create_symlink(replugged->slave_path, link);
  ASSERT_TRUE(d.wait_for("connected", std::chrono::seconds(15))) << d.log();
  for (int i = 0; i < 3; ++i, tod += 1.0) {
    replugged->write(cycle(tod, 74.7002, -95.0));
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
  EXPECT_TRUE(wait_json(port, "/api/v1/health", [&](const auto& j) {
    return j["sensors"]["receiver"]["last_age_s"].is_number() &&
           j["sensors"]["receiver"]["last_age_s"].template get<double>() < 2.0;  // heard again
  })) << d.log();
  // The link's own view: connected again, after one loss.
  h = get_json(port, "/api/v1/health");
  ASSERT_TRUE(h);
  EXPECT_EQ((*h)["links"]["receiver"]["state"], "connected") << h->dump();
  EXPECT_EQ((*h)["links"]["receiver"]["connects"], 2) << h->dump();
  EXPECT_GE((*h)["links"]["receiver"]["losses"].get<int>(), 1) << h->dump();
  EXPECT_EQ((*h)["links"]["can"]["state"], "off") << h->dump();

  // Errors are JSON with a 4xx.
  int status = 0;
  EXPECT_FALSE(get_json(port, "/api/v1/nowhere", &status));
  EXPECT_EQ(status, 404);

  // SIGHUP reopens the recording; SIGTERM stops with the final state.
  d.signal(SIGHUP);
  EXPECT_TRUE(d.wait_for("recording files reopened")) << d.log();
  // SIGHUP reads the file again: what can change while running does, the rest is named.
  std::string changed = read_text(dir / "plansd.toml") + "[log]\nlevel = \"debug\"\n";
  changed.replace(changed.find("baud = 9600"), 11, "baud = 9600\naiding = false");
  changed.replace(changed.find("magnetic_model = \"wmm2025\""), 26, "magnetic_model = \"igrf14\"");
  write_file(dir / "plansd.toml", changed);
  d.signal(SIGHUP);
  EXPECT_TRUE(d.wait_for("<5>SIGHUP: log level debug")) << d.log();
  EXPECT_TRUE(d.wait_for("<5>SIGHUP: aiding to the receiver off")) << d.log();
  EXPECT_TRUE(d.wait_for("<4>SIGHUP: [filter] changed: needs a restart")) << d.log();
  EXPECT_EQ(d.log().find("SIGHUP: [receiver]"), std::string::npos) << d.log();  // only the aiding changed there
  // A broken file is refused whole, with what is wrong, and plansd goes on as it was.
  write_file(dir / "plansd.toml", changed + "[api]\nlisten = 12\n");
  d.signal(SIGHUP);
  EXPECT_TRUE(d.wait_for("<3>SIGHUP: keeping the running configuration:")) << d.log();
  EXPECT_TRUE(get_json(port, "/api/v1/health")) << d.log();
  EXPECT_EQ(d.stop(SIGTERM), 0) << d.log();
  EXPECT_NE(d.log().find("<5>stopping on SIGTERM"), std::string::npos) << d.log();
  EXPECT_NE(d.log().find("final state:"), std::string::npos);
  const std::string recorded = read_text(dir / "rec" / "nmea.log");
  EXPECT_NE(recorded.find("$GPGGA,120000.00"), std::string::npos) << recorded.substr(0, 300);
  // Every line written reached plansd: 4 paced cycles, the burst's 30 and its bad line, 3 after the replug.
  EXPECT_EQ(std::count(recorded.begin(), recorded.end(), '\n'), 3 * (4 + 30 + 3) + 1) << recorded;
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace plans::system_test

namespace plans::system_test {
namespace {

TEST(PlansdLive, PingsSystemdsWatchdogWhenAskedTo) {
  const auto dir = temp_dir("watchdog");
  const int port = free_port();
  write_file(dir / "plansd.toml", "[can]\nenabled = false\n[receiver]\ndevice = \"\"\n[api]\nlisten = \"127.0.0.1:" +
                                      std::to_string(port) + "\"\n[storage]\ndatabase = \"" + (dir / "plans.db").string() + "\"\n");
  NotifySocket notify((dir / "notify").string());
  Plansd d(PLANSD, {"--config", (dir / "plansd.toml").string()},
           {"NOTIFY_SOCKET=" + notify.path, "WATCHDOG_USEC=600000"});
  ASSERT_TRUE(d.wait_for("plansd started")) << d.log();
  int pings = 0;
  bool ready = false;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (std::chrono::steady_clock::now() < end) {
    const auto m = notify.receive(std::chrono::milliseconds(100));
    ready |= m.find("READY=1") != std::string::npos;
    pings += m.find("WATCHDOG=1") != std::string::npos ? 1 : 0;
  }
  EXPECT_TRUE(ready);
  EXPECT_GE(pings, 5);  // every 200 ms: a third of WatchdogSec
  EXPECT_EQ(d.stop(SIGINT), 0) << d.log();
  EXPECT_NE(d.log().find("stopping on SIGINT"), std::string::npos);
  std::filesystem::remove_all(dir);
}

// The live stream of a running plansd, read by a raw client and by curl: the health at once, the
// receiver's fixes as `fix` frames, the 1 Hz position, and 503 past [api] max_stream_clients.
TEST(PlansdLive, StreamsHealthFixesAndPositionToABoundedNumberOfClients) {
  const auto dir = temp_dir("live-stream");
  Pty pty;
  const int port = free_port();
  write_file(dir / "plansd.toml", "[can]\nenabled = false\n[receiver]\ndevice = \"" + pty.slave_path +
                                      "\"\nbaud = 9600\n[api]\nlisten = \"127.0.0.1:" + std::to_string(port) +
                                      "\"\nmax_stream_clients = 2\n[storage]\ndatabase = \"" +
                                      (dir / "plans.db").string() + "\"\n");
  Plansd d(PLANSD, {"--config", (dir / "plansd.toml").string()});
  ASSERT_TRUE(d.wait_for("plansd started")) << d.log();
  api::test::Conn client(port);
  ASSERT_TRUE(client.send("GET /api/v1/stream HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"));
  std::string got;
  const auto has = [&](const std::string& needle) { return got.find(needle) != std::string::npos; };
  got = client.read_until(std::chrono::seconds(5), nullptr, [](const std::string& s) {
    return s.find("event: health\n") != std::string::npos;
  });
  ASSERT_TRUE(has("event: health\ndata: {\"status\":\"fault\"")) << got;

  // curl, a second client, gets the same; a third (while curl holds its place) gets 503.
  std::thread curl([&] {
    const auto r = run({"curl", "-sN", "--max-time", "4", "http://127.0.0.1:" + std::to_string(port) + "/api/v1/stream"});
    EXPECT_NE(r.output.find("event: health\ndata: {"), std::string::npos) << r.output;
  });
  std::this_thread::sleep_for(std::chrono::seconds(1));
  int status = 0;
  EXPECT_FALSE(get_json(port, "/api/v1/stream", &status));
  EXPECT_EQ(status, 503);

  double tod = 12 * 3600.0;
  for (int i = 0; i < 5; ++i, tod += 1.0) {
    pty.write(cycle(tod, 74.7, -95.0));
    got += client.read_until(std::chrono::seconds(1), nullptr, [](const std::string&) { return false; });
  }
  got += client.read_until(std::chrono::seconds(3), nullptr, [&](const std::string& more) {
    return (got + more).find("event: position\n") != std::string::npos;
  });
  curl.join();
  EXPECT_TRUE(has("event: fix\ndata: {\"time\":\"2026-12-14T12:00:0")) << got;
  EXPECT_TRUE(has("\"source\":\"gnss\",\"lat_deg\":74.7")) << got;
  EXPECT_TRUE(has("event: position\ndata: {\"time\":\"2026-12-14T12")) << got;
  EXPECT_EQ(d.stop(), 0) << d.log();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace plans::system_test
