// What a new vehicle integrator tripped over (issue 12), re-tried as they did it, with the programs
// as processes: a simulated hour (plans-sim record) stored by `plansd --replay --db`, then plansd
// live on the same file; a recording with bad lines; health with silent sensors and a configured
// start; the record read back with plansctl, from the API and from the file.
// GCC 12 warns falsely inside std::regex's std::function under -fsanitize (-Wmaybe-uninitialized in
// bits/std_function.h, GCC bug 105562), which -Werror would make an error in the sanitizer build.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <algorithm>
#include <regex>
#include <sstream>

#include "tests/system/plansd_process.hpp"

namespace plans::system_test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string sql(const fs::path& db, const std::string& query) {
  auto r = run({"sqlite3", "-readonly", db.string(), query});
  while (!r.output.empty() && r.output.back() == '\n') r.output.pop_back();
  return r.output;
}
long long sql_int(const fs::path& db, const std::string& query) { return std::stoll(sql(db, query)); }

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// A live plansd with neither CAN nor receiver, on `db`, its API on `port`; `extra` is more TOML.
std::string live_config(const fs::path& db, int port, const std::string& extra = "") {
  return "[can]\nenabled = false\n[receiver]\ndevice = \"\"\n[api]\nlisten = \"127.0.0.1:" + std::to_string(port) +
         "\"\n[storage]\ndatabase = \"" + db.string() + "\"\n" + extra;
}

class Integrator : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(temp_dir("integrator"));
    const auto rec = run({PLANS_SIM, "record", "--scenario", "gnss-windows-gc-65n", "--hours", "1", "--out",
                          session().string()});
    ASSERT_EQ(rec.status, 0) << rec.output;
    const auto replay = run({PLANSD, "--replay", session().string(), "--db", db().string()});
    ASSERT_EQ(replay.status, 0) << replay.output;
  }
  static void TearDownTestSuite() {
    if (dir_) fs::remove_all(*dir_);
    delete dir_;
  }
  void SetUp() override { ASSERT_TRUE(dir_ && fs::exists(db())) << "the suite's set-up failed"; }
  static fs::path session() { return *dir_ / "session"; }
  static fs::path db() { return *dir_ / "plans.db"; }
  static inline fs::path* dir_ = nullptr;
};

// Item 1: a live daemon on the replayed database keeps the session (it is the newest data stored),
// whatever the system clock says of its age.
TEST_F(Integrator, ALiveDaemonKeepsAReplayedSessionFromMonthsAgo) {
  const auto copy = *dir_ / "retention.db";
  fs::copy_file(db(), copy);
  ASSERT_EQ(sql_int(copy, "SELECT count(*) FROM track"), 3600);
  const auto fixes = sql_int(copy, "SELECT count(*) FROM fixes");
  ASSERT_GT(fixes, 100);
  const int port = free_port();
  write_file(*dir_ / "retention.toml", live_config(copy, port, "retention_days = 30\n"));
  Plansd live(PLANSD, {"--config", (*dir_ / "retention.toml").string()});
  ASSERT_TRUE(live.wait_for("plansd started")) << live.log();
  std::this_thread::sleep_for(std::chrono::seconds(4));
  EXPECT_EQ(live.stop(), 0) << live.log();
  EXPECT_EQ(sql_int(copy, "SELECT count(*) FROM track"), 3600) << live.log();
  EXPECT_EQ(sql_int(copy, "SELECT count(*) FROM fixes"), fixes);
  // Nothing was deleted, so there is no retention event; were there one, it would be in the log too.
  EXPECT_EQ(sql_int(copy, "SELECT count(*) FROM events WHERE kind = 'retention'"), 0);
  EXPECT_EQ(live.log().find("retention: deleted"), std::string::npos) << live.log();
}

// Item 2: unreadable lines and a timestamp from long before the session are refused, counted by
// file and reason, named with their line numbers; the duration is the accepted lines'; exit 1.
TEST_F(Integrator, AReplayRefusesBadLinesNamesThemAndFailsUnlessLenient) {
  const auto bad = *dir_ / "bad-session";
  fs::create_directories(bad);
  for (const char* f : {"can.log", "nmea.log", "session.toml"}) fs::copy_file(session() / f, bad / f);
  const auto can_lines = lines_of(read_text(bad / "can.log")).size();
  const auto nmea_lines = lines_of(read_text(bad / "nmea.log")).size();
  std::ofstream(bad / "can.log", std::ios::app) << "(17829x0400.250000) can0 300#0B000000FA00002F\n";
  std::ofstream(bad / "nmea.log", std::ios::app) << "(0000000001.000000) $GPGGA,bad*00\n";
  const auto r = run({PLANSD, "--replay", bad.string()});
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("refused can.log:" + std::to_string(can_lines + 1) + ": unreadable candump line"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("refused nmea.log:" + std::to_string(nmea_lines + 1) + ": timestamp goes back"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("can.log: 1 line refused (1 unreadable candump line)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("nmea.log: 1 line refused (1 timestamp goes back)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("2 refused; 3600 s of session"), std::string::npos) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(3600 s of session in [0-9.]+ s \([0-9]+x real time\))")))
      << r.output;
  EXPECT_EQ(run({PLANSD, "--replay", bad.string(), "--lenient"}).status, 0);
  EXPECT_EQ(run({PLANSD, "--replay", session().string()}).status, 0);  // the clean recording
}

// Item 3: with a start position configured the filter starts at once; every problem is listed,
// sensors never heard among them; plansctl status says fault in its exit status.
TEST_F(Integrator, HealthListsEveryProblemAndAConfiguredStartEndsThe503) {
  const int port = free_port();
  const auto config = *dir_ / "health.toml";
  write_file(config, "[can]\ninterface = \"nocan9\"\n[receiver]\ndevice = \"\"\n[api]\nlisten = \"127.0.0.1:" +
                         std::to_string(port) + "\"\n[storage]\ndatabase = \"" + (*dir_ / "health.db").string() +
                         "\"\n[filter.start]\nlat_deg = 74.6973\nlon_deg = -94.8297\n");
  Plansd live(PLANSD, {"--config", config.string()});
  ASSERT_TRUE(live.wait_for("plansd started")) << live.log();
  const auto health = wait_json(port, "/api/v1/health", [](const json& j) {
    const auto& p = j["problems"];
    return std::find(p.begin(), p.end(), "fluxvalve: never heard") != p.end();
  });
  ASSERT_TRUE(health) << live.log();
  const auto& problems = (*health)["problems"];
  EXPECT_EQ((*health)["status"], "fault");
  for (const char* p : {"odometer: never heard", "gyro: never heard", "fluxvalve: never heard"}) {
    EXPECT_NE(std::find(problems.begin(), problems.end(), p), problems.end()) << p << ": " << health->dump();
  }
  EXPECT_TRUE(std::any_of(problems.begin(), problems.end(), [](const json& p) {
    return p.get<std::string>().rfind("CAN nocan9 ", 0) == 0;
  })) << health->dump();
  EXPECT_TRUE((*health)["inputs"]["gyro"]["stale"].get<bool>());
  int status = 0;
  const auto position = get_json(port, "/api/v1/position", &status);
  ASSERT_EQ(status, 200);
  EXPECT_NEAR((*position)["lat_deg"].get<double>(), 74.6973, 1e-6);
  const auto ctl = run({PLANSCTL, "status", "--url", "http://127.0.0.1:" + std::to_string(port)});
  EXPECT_EQ(ctl.status, 4) << ctl.output;
  EXPECT_NE(ctl.output.find("problem    gyro: never heard"), std::string::npos) << ctl.output;
  EXPECT_EQ(live.stop(), 0);
  EXPECT_EQ(live.log().find("waiting for a start position"), std::string::npos) << live.log();

  // Without a start position: the shutdown line says why it never navigated.
  const int port2 = free_port();
  write_file(*dir_ / "nostart.toml", live_config(*dir_ / "nostart.db", port2));
  Plansd idle(PLANSD, {"--config", (*dir_ / "nostart.toml").string()});
  ASSERT_TRUE(idle.wait_for("plansd started")) << idle.log();
  EXPECT_EQ(idle.stop(), 0);
  EXPECT_NE(idle.log().find("final state: not navigating: no start position: waiting for a fix"), std::string::npos)
      << idle.log();
}

// Item 4: every row of a replayed database is on the session's clock, restarts included.
TEST_F(Integrator, AReplayedDatabaseIsOnTheSessionsClockThroughout) {
  const auto first = sql_int(db(), "SELECT min(time_us) FROM track");
  const auto last = sql_int(db(), "SELECT max(time_us) FROM track");
  EXPECT_EQ(sql_int(db(), "SELECT count(*) FROM events WHERE time_us < " + std::to_string(first) +
                              " OR time_us > " + std::to_string(last)),
            0)
      << sql(db(), "SELECT time_us, kind, detail FROM events");
  EXPECT_EQ(sql(db(), "SELECT kind FROM events WHERE kind IN ('cold_start', 'resume') LIMIT 1"), "cold_start");
  const auto restarts = lines_of(sql(db(), "SELECT time_us || ' ' || detail FROM events WHERE kind = 'restart' ORDER BY id"));
  ASSERT_EQ(restarts.size(), 2u);
  EXPECT_NE(restarts[0].find("replay of " + session().string() + " started"), std::string::npos) << restarts[0];
  EXPECT_EQ(restarts[0].substr(0, restarts[0].find(' ')), std::to_string(first));
  EXPECT_NE(restarts[1].find("finished"), std::string::npos) << restarts[1];
  EXPECT_EQ(restarts[1].substr(0, restarts[1].find(' ')), std::to_string(last));
}

// Item 6: fixes, events and the track read back with plansctl, offline from the file and from a
// running plansd, as CSV, JSON and a table; the CSV starts at UTC.
TEST_F(Integrator, PlansctlReadsTheRecordFromTheFileAndFromTheApiAlike) {
  const auto fixes = sql_int(db(), "SELECT count(*) FROM fixes");
  const auto csv = run({PLANSCTL, "fixes", "--db", db().string(), "--csv", "--limit", "10000"});
  ASSERT_EQ(csv.status, 0) << csv.output;
  const auto rows = lines_of(csv.output);
  ASSERT_EQ(static_cast<long long>(rows.size()), fixes + 1);
  EXPECT_EQ(rows[0], "time,source,lat_deg,lon_deg,sigma_m,innovation_north_m,innovation_east_m,test_ratio,accepted,reason");
  EXPECT_EQ(rows[1].rfind("2026-07-02T00:00:", 0), 0u) << rows[1];

  const auto track = run({PLANSCTL, "track", "--db", db().string(), "--csv", "--limit", "3"});
  ASSERT_EQ(track.status, 0) << track.output;
  const auto points = lines_of(track.output);
  ASSERT_GE(points.size(), 4u) << track.output;
  EXPECT_EQ(points[0], "time,lat_deg,lon_deg,height_m,heading_deg,speed_mps,sigma_north_m,sigma_east_m");
  EXPECT_EQ(points[1].rfind("2026-07-02T00:00:01.000Z,", 0), 0u) << points[1];
  EXPECT_NE(track.output.find("more points follow: plansctl track --since 2026-07-02T00:00:04"), std::string::npos)
      << track.output;
  // plansd --replay --track-csv: the same columns, and no row without a time.
  const auto replay_csv = run({PLANSD, "--replay", session().string(), "--track-csv", "-"});
  const auto replayed = lines_of(replay_csv.output);
  ASSERT_GT(replayed.size(), 3u);
  EXPECT_EQ(replayed[0], points[0]);
  EXPECT_EQ(replayed[1].rfind("2026-07-02T00:00:01.000Z,", 0), 0u) << replayed[1];

  const auto events = run({PLANSCTL, "events", "--db", db().string()});
  ASSERT_EQ(events.status, 0) << events.output;
  EXPECT_NE(events.output.find("cold_start"), std::string::npos) << events.output;

  // The same documents from a running plansd on the file.
  const int port = free_port();
  write_file(*dir_ / "reader.toml", live_config(*dir_ / "reader.db", port));
  fs::copy_file(db(), *dir_ / "reader.db");
  Plansd live(PLANSD, {"--config", (*dir_ / "reader.toml").string()});
  ASSERT_TRUE(live.wait_for("plansd started")) << live.log();
  const std::string url = "http://127.0.0.1:" + std::to_string(port);
  for (const char* what : {"fixes", "track"}) {
    const auto offline = run({PLANSCTL, what, "--db", db().string(), "--json", "--limit", "50"});
    const auto online = run({PLANSCTL, what, "--url", url, "--json", "--limit", "50"});
    ASSERT_EQ(online.status, 0) << online.output;
    EXPECT_EQ(json::parse(online.output), json::parse(offline.output)) << what;
  }
  const auto api_events = get_json(port, "/api/v1/events?limit=2");
  ASSERT_TRUE(api_events);
  EXPECT_EQ((*api_events)["count"], 2);
  EXPECT_TRUE((*api_events).contains("next_since"));
  int status = 0;
  get_json(port, "/api/v1/fixes?limit=0", &status);
  EXPECT_EQ(status, 400);
  EXPECT_EQ(live.stop(), 0);
  // Bad usage is named.
  const auto both = run({PLANSCTL, "fixes", "--db", db().string(), "--url", url});
  EXPECT_EQ(both.status, 2);
  EXPECT_NE(both.output.find("--url and --db exclude each other"), std::string::npos) << both.output;
}

}  // namespace
}  // namespace plans::system_test
