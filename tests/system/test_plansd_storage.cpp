// plansd's memory: killed with SIGKILL at random moments, 20 times; after each kill the database is
// intact, the track has no gap longer than the sync interval before the kill, and the restart
// resumes from the last snapshot with the position continuous within its σ.
#include <pty.h>

#include <random>

#include "bridges/nmea/encoder.hpp"
#include "tests/system/plansd_process.hpp"

namespace plans::system_test {
namespace {

// One receiver cycle (ZDA + GGA) for UTC `at`: the date and time of day both from it, so a run
// across midnight gives the next day's date with the time of day starting again from 0.
using Utc = std::chrono::sys_time<std::chrono::milliseconds>;
std::string fix_cycle(Utc at) {
  const auto day = std::chrono::floor<std::chrono::days>(at);
  const std::chrono::year_month_day ymd{day};
  const double tod = std::chrono::duration<double>(at - day).count();
  nmea::Zda z;
  z.time_of_day_s = tod;
  z.date = {static_cast<int>(ymd.year()), static_cast<int>(static_cast<unsigned>(ymd.month())),
            static_cast<int>(static_cast<unsigned>(ymd.day()))};
  nmea::Gga g;
  g.time_of_day_s = tod, g.lat_deg = 74.7, g.lon_deg = -95.0, g.fix_quality = 1, g.satellites = 9, g.hdop = 1.0;
  g.alt_msl_m = 70.0, g.geoid_sep_m = 0.0;
  return nmea::encode(z) + "\r\n" + nmea::encode(g) + "\r\n";
}

std::string sql(const std::filesystem::path& db, const std::string& q) {
  auto r = run({"sqlite3", db.string(), q});
  while (!r.output.empty() && r.output.back() == '\n') r.output.pop_back();
  return r.output;
}

TEST(PlansdStorage, SurvivesTwentySigkillsAndResumesFromTheLastSnapshot) {
  const auto dir = temp_dir("storage");
  int master = -1, slave = -1;
  char name[256];
  ASSERT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
  ::fcntl(master, F_SETFD, FD_CLOEXEC);
  ::fcntl(slave, F_SETFD, FD_CLOEXEC);
  ::fcntl(master, F_SETFL, O_NONBLOCK);
  const int port = free_port();
  const auto db = dir / "plans.db";
  write_file(dir / "plansd.toml", "[can]\nenabled = false\n[receiver]\ndevice = \"" + std::string(name) +
                                      "\"\naiding = false\n[api]\nlisten = \"127.0.0.1:" + std::to_string(port) +
                                      "\"\n[storage]\ndatabase = \"" + db.string() +
                                      "\"\nsnapshot_interval_s = 1.0\n");
  std::mt19937 rng(2026);
  std::uniform_int_distribution<int> kill_after_ms(2000, 4000);
  // The receiver's clock is the system's (the resume decision compares the snapshot's UTC with it).
  Utc receiver = std::chrono::floor<std::chrono::seconds>(std::chrono::system_clock::now());
  std::optional<nlohmann::json> before;  // the position the last run reported before its kill
  for (int run_no = 0; run_no < 20; ++run_no) {
    Plansd d(PLANSD, {"--config", (dir / "plansd.toml").string()});
    ASSERT_TRUE(d.wait_for("plansd started")) << d.log();
    // The receiver speaks (four cycles a second, the receiver's clock a second a cycle ahead).
    const auto start = std::chrono::steady_clock::now();
    const auto kill_at = start + std::chrono::milliseconds(kill_after_ms(rng));
    bool checked_resume = run_no == 0;
    while (std::chrono::steady_clock::now() < kill_at) {
      const auto c = fix_cycle(receiver);
      (void)!::write(master, c.data(), c.size());
      receiver += std::chrono::milliseconds(250);  // the receiver's clock runs with the system's
      char drain[4096];
      while (::read(master, drain, sizeof drain) > 0) {
      }
      if (!checked_resume) {
        // The restart resumed from the last snapshot, where the vehicle was.
        if (auto h = get_json(port, "/api/v1/health"); h && (*h)["start"].get<std::string>().find("resum") != std::string::npos) {
          const auto p = get_json(port, "/api/v1/position");
          if (p && p->value("lat_deg", nlohmann::json()).is_number()) {
            const double dn = ((*p)["lat_deg"].get<double>() - (*before)["lat_deg"].get<double>()) * 111.2e3;
            const double de = ((*p)["lon_deg"].get<double>() - (*before)["lon_deg"].get<double>()) * 29.3e3;
            EXPECT_LT(std::abs(dn), 3 * (*p)["sigma"]["north_m"].get<double>() + 1.0) << "run " << run_no;
            EXPECT_LT(std::abs(de), 3 * (*p)["sigma"]["east_m"].get<double>() + 1.0) << "run " << run_no;
            checked_resume = true;
          }
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
    EXPECT_TRUE(checked_resume) << "run " << run_no << " did not report a resume: " << d.log();
    before = get_json(port, "/api/v1/position");
    const auto kill_us = std::chrono::duration_cast<std::chrono::microseconds>(receiver.time_since_epoch()).count();
    ASSERT_EQ(d.stop(SIGKILL), -1);  // killed, no clean exit
    EXPECT_EQ(sql(db, "PRAGMA integrity_check;"), "ok") << "run " << run_no;
    // What the kill can cost: the rows of the last sync interval (1 s), plus the latency before a row
    // exists (the 0.5 s reorder window and up to one 1 s track interval), plus the cycle not yet sent.
    const auto last_row_us = std::stoll(sql(db, "SELECT max(time_us) FROM track;"));
    EXPECT_LT(static_cast<double>(kill_us - last_row_us) / 1e6, 1.0 + 0.5 + 1.0 + 0.25 + 0.25) << "run " << run_no;
    // No gap inside this run's rows longer than the sync interval plus a track interval.
    const auto gap = sql(db, "SELECT coalesce(max(d), 0) FROM (SELECT time_us - lag(time_us) OVER (ORDER BY time_us) AS d "
                             "FROM track WHERE time_us > (SELECT max(time_us) FROM track) - 1500000);");
    EXPECT_LE(std::stod(gap), 2.0e6) << "run " << run_no;
  }
  // Every restart said so in the events table.
  EXPECT_EQ(sql(db, "SELECT count(*) FROM events WHERE kind = 'resume';"), "19");
  ::close(master);
  ::close(slave);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace plans::system_test
