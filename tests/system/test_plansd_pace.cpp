// plansd --replay DIR --pace X [--hold]: a plans-sim session replayed at X × real time with
// everything up as live. The API answers and moves during the run, the stream sends positions, the
// stored track is the fast replay's, refusals show in /health, and plansd ends by itself (or holds).
#include <cmath>
#include <map>

#include "tests/system/plansd_process.hpp"

namespace plans::system_test {
namespace {

// A session of the scenario (180 s of recording) and a configuration beside it: the session's own
// (session.toml) with the API on a free port and a token of the test's.
struct Session {
  std::filesystem::path dir, session, config;
  int port = 0;
  explicit Session(const std::string& name) : dir(temp_dir(name)), session(dir / "session"), config(dir / "plansd.toml") {
    const auto rec = run({PLANS_SIM, "record", "--scenario", "gnss-windows-gc-65n", "--hours", "0.05", "--out",
                          session.string(), "--seed", "3"});
    EXPECT_EQ(rec.status, 0) << rec.output;
    port = free_port();
    write_token(dir);
    write_file(config, read_text(session / "session.toml") + "[api]\nlisten = \"127.0.0.1:" + std::to_string(port) +
                           "\"\ntoken_file = \"" + (dir / "api-token").string() + "\"\n");
  }
  ~Session() { std::filesystem::remove_all(dir); }
  std::vector<std::string> args(const std::vector<std::string>& more) const {
    std::vector<std::string> a{"--replay", session.string(), "--config", config.string()};
    a.insert(a.end(), more.begin(), more.end());
    return a;
  }
};

struct Point {
  double lat, lon;
};
// plansctl track --db FILE --json: time → position.
std::map<std::string, Point> stored_track(const std::filesystem::path& db) {
  const auto r = run({PLANSCTL, "track", "--db", db.string(), "--json", "--limit", "10000"});
  EXPECT_EQ(r.status, 0) << r.output;
  std::map<std::string, Point> points;
  const auto page = nlohmann::json::parse(r.output);
  for (const auto& p : page["points"]) {
    points[p["time"].get<std::string>()] = {p["lat_deg"].get<double>(), p["lon_deg"].get<double>()};
  }
  return points;
}

bool has_replay(const nlohmann::json& health) { return health.contains("replay"); }
bool finished(const nlohmann::json& health) { return has_replay(health) && health["replay"].value("finished", false); }

TEST(PlansdPace, ReplaysAtPaceThroughTheLiveApiAndStoresTheFastReplaysTrack) {
  const Session s("pace");
  const auto t0 = std::chrono::steady_clock::now();
  // 180 s of session at 25x: about 7 s.
  Plansd d(PLANSD, s.args({"--pace", "25", "--db", (s.dir / "paced.db").string()}));
  const auto first = wait_json(s.port, "/api/v1/position", [](const auto&) { return true; });
  ASSERT_TRUE(first) << d.log();
  // The main loop gives the feeder's counts to the filter every 100 ms: /health has them soon after.
  const auto health = wait_json(s.port, "/api/v1/health", has_replay, std::chrono::seconds(2));
  ASSERT_TRUE(health) << d.log();
  const auto& replay = (*health)["replay"];
  EXPECT_EQ(replay["pace"], 25.0);
  EXPECT_EQ(replay["finished"], false);
  EXPECT_EQ(replay["refused_total"], 0);
  EXPECT_EQ(replay["dir"], s.session.string());
  EXPECT_GT(replay["files"]["can.log"]["lines"].get<int>(), 0);
  EXPECT_LT(replay["session_s"].get<double>(), 170.0) << "the session is paced, not run at once";

  // The stream's 1 Hz positions, while the session runs on.
  const auto stream = run({"curl", "-sN", "--max-time", "2.5", "http://127.0.0.1:" + std::to_string(s.port) + "/api/v1/stream"});
  std::size_t positions = 0;
  for (auto at = stream.output.find("event: position\ndata: {"); at != std::string::npos;
       at = stream.output.find("event: position\ndata: {", at + 1)) {
    ++positions;
  }
  EXPECT_GE(positions, 2u) << stream.output;

  // It moves: 10 m/s of session time at 25x is 250 m a second.
  const auto later = get_json(s.port, "/api/v1/position");
  ASSERT_TRUE(later) << d.log();
  const double moved_m = std::hypot(((*later)["lat_deg"].get<double>() - (*first)["lat_deg"].get<double>()) * 111.2e3,
                                    ((*later)["lon_deg"].get<double>() - (*first)["lon_deg"].get<double>()) * 47.0e3);
  EXPECT_GT(moved_m, 300.0);
  EXPECT_GT((*later)["time"].get<std::string>(), (*first)["time"].get<std::string>());

  EXPECT_EQ(d.wait_exit(std::chrono::seconds(30)), 0) << d.log();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(wall_s, 180.0 / 25 - 0.5) << "paced at 25x";
  EXPECT_LT(wall_s, 180.0 / 25 + 8.0);
  EXPECT_NE(d.log().find("finished"), std::string::npos) << d.log();
  EXPECT_NE(d.log().find("0 refused"), std::string::npos) << d.log();

  // The same filter on the same inputs: the fast replay's stored track, point for point.
  const auto fast = run({PLANSD, "--replay", s.session.string(), "--config", s.config.string(), "--db",
                         (s.dir / "fast.db").string()});
  ASSERT_EQ(fast.status, 0) << fast.output;
  const auto a = stored_track(s.dir / "fast.db"), b = stored_track(s.dir / "paced.db");
  int common = 0;
  double worst_m = 0;
  for (const auto& [time, p] : a) {
    const auto q = b.find(time);
    if (q == b.end()) continue;
    ++common;
    worst_m = std::max(worst_m, std::hypot((p.lat - q->second.lat) * 111.2e3, (p.lon - q->second.lon) * 47.0e3));
  }
  std::printf("fast %zu points, paced %zu, %d at the same times, worst difference %.6f m\n", a.size(), b.size(),
              common, worst_m);
  EXPECT_GE(common, 175);
  EXPECT_EQ(static_cast<std::size_t>(common), a.size()) << "every point of the fast replay is in the paced one";
  EXPECT_LE(b.size(), a.size() + 2) << "the paced one may add the first points, before the receiver's UTC";
  EXPECT_LT(worst_m, 0.01);
}

TEST(PlansdPace, HoldsTheFinalStateUntilSigterm) {
  const Session s("pace-hold");
  Plansd d(PLANSD, s.args({"--pace", "90", "--hold"}));
  ASSERT_TRUE(d.wait_for("holding the final state", std::chrono::seconds(20))) << d.log();
  const auto health = wait_json(s.port, "/api/v1/health", finished,
                                std::chrono::seconds(5));
  ASSERT_TRUE(health) << d.log();
  EXPECT_NEAR((*health)["replay"]["session_s"].get<double>(), 179.75, 1.0);
  const auto a = get_json(s.port, "/api/v1/position");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const auto b = get_json(s.port, "/api/v1/position");
  ASSERT_TRUE(a && b) << d.log();
  EXPECT_EQ((*a)["lat_deg"], (*b)["lat_deg"]) << "held: the final state stays";
  EXPECT_EQ((*a)["time"], (*b)["time"]);
  EXPECT_EQ((*b)["status"], "ok") << b->dump();
  // Without --db: a temporary database, so the track is there to read.
  const auto track = get_json(s.port, "/api/v1/track?limit=10000");
  ASSERT_TRUE(track) << d.log();
  EXPECT_GE((*track)["count"].get<int>(), 175);
  EXPECT_EQ(d.stop(SIGTERM), 0) << d.log();
  EXPECT_NE(d.log().find("stopping on SIGTERM"), std::string::npos);
  const auto at = d.log().find("removed at exit");
  ASSERT_NE(at, std::string::npos) << d.log();
  const auto line = d.log().substr(0, at);
  const auto db = line.substr(line.rfind("storing the replayed session in ") + 32);
  EXPECT_FALSE(std::filesystem::exists(db.substr(0, db.find(','))));
}

TEST(PlansdPace, RefusedLinesAreCountedInHealthAndGiveExitStatusOne) {
  const Session s("pace-refused");
  {
    // A corrupted line in the middle of can.log.
    auto text = read_text(s.session / "can.log");
    const auto middle = text.find('\n', text.size() / 2) + 1;
    text.insert(middle, "(17829x0400.250000) can0 300#0B000000FA00002F\n");
    write_file(s.session / "can.log", text);
  }
  Plansd d(PLANSD, s.args({"--pace", "90", "--hold", "--lenient"}));
  const auto health = wait_json(s.port, "/api/v1/health", finished,
                                std::chrono::seconds(20));
  ASSERT_TRUE(health) << d.log();
  const auto& replay = (*health)["replay"];
  EXPECT_EQ(replay["refused_total"], 1) << replay.dump();
  EXPECT_EQ(replay["files"]["can.log"]["refused"]["unreadable candump line"], 1) << replay.dump();
  EXPECT_EQ(replay["files"]["can.log"]["refused_total"], 1);
  EXPECT_EQ(replay["files"]["nmea.log"]["refused_total"], 0);
  EXPECT_EQ(d.stop(SIGTERM), 0) << d.log() << " (--lenient)";
  EXPECT_NE(d.log().find("can.log: 1 line refused"), std::string::npos) << d.log();

  Plansd strict(PLANSD, s.args({"--pace", "200"}));
  EXPECT_EQ(strict.wait_exit(std::chrono::seconds(20)), 1) << strict.log();
  EXPECT_NE(strict.log().find("exit status 1"), std::string::npos) << strict.log();
}

TEST(PlansdPace, BadUsageNamesTheOption) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"--pace", "10"}, "--pace needs --replay"},
      {{"--replay", "/nonexistent", "--hold"}, "--hold needs --pace"},
      {{"--replay", "/nonexistent", "--pace", "0"}, "--pace must be > 0"},
      {{"--replay", "/nonexistent", "--pace", "-3"}, "--pace must be > 0"},
      {{"--replay", "/nonexistent", "--pace", "fast"}, "--pace needs a number, not 'fast'"},
      {{"--replay", "/nonexistent", "--pace", "10x"}, "--pace needs a number, not '10x'"},
      {{"--replay", "/nonexistent", "--pace", "inf"}, "--pace needs a number"},
      {{"--replay", "/nonexistent", "--pace"}, "--pace needs a value"},
      {{"--replay", "/nonexistent", "--pace", "2", "--pace", "3"}, "--pace given twice"},
      {{"--replay", "/nonexistent", "--pace", "2", "--track-csv", "-"}, "--track-csv"},
  };
  for (const auto& [args, message] : cases) {
    std::vector<std::string> argv{PLANSD};
    argv.insert(argv.end(), args.begin(), args.end());
    const auto r = run(argv);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << message << ": " << r.output;
  }
  const auto help = run({PLANSD, "--help"});
  EXPECT_NE(help.output.find("--pace X"), std::string::npos);
  EXPECT_NE(help.output.find("--hold"), std::string::npos);
  // A session that is not there: the fast replay's error, exit 1.
  const auto missing = run({PLANSD, "--replay", "/nonexistent", "--pace", "5"});
  EXPECT_EQ(missing.status, 1) << missing.output;
  EXPECT_NE(missing.output.find("can.log"), std::string::npos) << missing.output;
}

}  // namespace
}  // namespace plans::system_test
