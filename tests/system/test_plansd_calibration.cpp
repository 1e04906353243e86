// plansd and its database's calibrations, fixes and events: the latest calibration of each kind is
// loaded at start and applied (a calibrated odometer scale replaces the configured one exactly), is
// named in the log and the events, and travels with every snapshot; every fix is stored with what
// the filter made of it, and the filter's events (DG resets) are stored too.
#include <cmath>
#include <sstream>

#include "tests/system/plansd_process.hpp"

namespace plans::system_test {
namespace {

std::string sql(const std::filesystem::path& db, const std::string& q) {
  auto r = run({"sqlite3", db.string(), q});
  while (!r.output.empty() && r.output.back() == '\n') r.output.pop_back();
  return r.output;
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(PlansdCalibration, TheLatestCalibrationIsAppliedAtStartAndFixesAndEventsAreStored) {
  const auto dir = temp_dir("calibration");
  const auto session = dir / "session";
  auto r = run({PLANS_SIM, "record", "--scenario", "paper-dg-pole", "--hours", "2.5", "--out", session.string(),
                "--seed", "3"});
  ASSERT_EQ(r.status, 0) << r.output;
  // The reference: the session as recorded (odometer scale 0.2094 m/pulse, the simulator's).
  r = run({PLANSD, "--replay", session.string(), "--track-csv", (dir / "reference.csv").string()});
  ASSERT_EQ(r.status, 0) << r.output;

  // A configuration with the scale 5 % wrong: navigating with it gives another track.
  const std::string toml = read_text(session / "session.toml");
  ASSERT_NE(toml.find("metres_per_pulse = 0.2094"), std::string::npos) << toml;
  write_file(dir / "wrong.toml", replace(toml, "metres_per_pulse = 0.2094", "metres_per_pulse = 0.1990"));
  r = run({PLANSD, "--replay", session.string(), "--config", (dir / "wrong.toml").string(), "--track-csv",
           (dir / "wrong.csv").string()});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(read_text(dir / "wrong.csv"), read_text(dir / "reference.csv"));

  // The database holds an old wrong calibration and the newer right one: the latest wins, and the
  // track is exactly the reference's.
  const auto db = dir / "plans.db";
  r = run({PLANSD, "--replay", session.string(), "--config", (dir / "wrong.toml").string(), "--db", db.string()});
  ASSERT_EQ(r.status, 0) << r.output;  // creates the database (and stores this run)
  ASSERT_EQ(sql(db, "DELETE FROM snapshot_calibration; DELETE FROM snapshots; DELETE FROM events; DELETE FROM fixes; "
                    "DELETE FROM track;"),
            "");
  for (const auto& [scale, method, obtained] : {std::tuple{"0.2094", "survey drive 2025", "2025-06-15T08:00:00Z"},
                                                std::tuple{"0.2500", "survey drive 2023", "2023-06-15T08:00:00Z"}}) {
    r = run({PLANSCTL, "calibration", "add", "--db", db.string(), "--kind", "odometer_scale", "--metres-per-pulse",
             scale, "--method", method, "--obtained", obtained});
    ASSERT_EQ(r.status, 0) << r.output;
  }
  r = run({PLANSD, "--replay", session.string(), "--config", (dir / "wrong.toml").string(), "--db", db.string(),
           "--track-csv", (dir / "calibrated.csv").string()});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("calibration applied: odometer scale 0.209400 m/pulse, survey drive 2025, obtained 2025-06-15T08:00:00"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(read_text(dir / "calibrated.csv"), read_text(dir / "reference.csv"));

  // The calibration in use is in the events and with every snapshot.
  EXPECT_EQ(sql(db, "SELECT count(*) FROM events WHERE kind = 'calibration' AND detail LIKE 'applied: odometer scale 0.209400%'"),
            "1");
  EXPECT_EQ(sql(db, "SELECT count(*) FROM events WHERE kind = 'calibration' AND detail LIKE 'calibration entered:%'"),
            "2");
  const auto snapshots = sql(db, "SELECT count(*) FROM snapshots");
  EXPECT_GE(std::stoi(snapshots), 1);  // a replay outruns the writer, which keeps the newest waiting snapshot
  EXPECT_EQ(sql(db, "SELECT count(*) FROM snapshot_calibration WHERE kind = 'odometer_scale' AND "
                    "method = 'survey drive 2025'"),
            snapshots);

  // Every Transit-type fix the simulator sent is stored with its outcome; DG resets are events.
  const std::string ltf = read_text(session / "nmea.log");
  std::size_t transits = 0;
  for (auto at = ltf.find("$PPLTF"); at != std::string::npos; at = ltf.find("$PPLTF", at + 1)) ++transits;
  ASSERT_GE(transits, 3u);
  EXPECT_EQ(sql(db, "SELECT count(*) FROM fixes WHERE source = 'transit'"), std::to_string(transits));
  // Each with its outcome: used (no reason, inside the gate) or not (and why).
  EXPECT_EQ(sql(db, "SELECT count(*) FROM fixes WHERE (accepted = 1 AND reason = '' AND sigma_m > 0 AND "
                    "test_ratio BETWEEN 0 AND 1) OR (accepted = 0 AND reason <> '')"),
            std::to_string(transits));
  EXPECT_GE(std::stoi(sql(db, "SELECT count(*) FROM fixes WHERE accepted = 1")), static_cast<int>(transits) - 2);
  // Keyed by the closest approach, which the receiver reports minutes later.
  // The first $PPLTF's time field (hhmmss.ss) on the session's date, 1985-07-02 (489 110 400 s).
  const auto first_ltf = ltf.find("$PPLTF,");
  const std::string hhmmss = ltf.substr(first_ltf + 7, ltf.find(',', first_ltf + 7) - first_ltf - 7);
  const long long tca_cs = 489110400LL * 100 + std::stoll(hhmmss.substr(0, 2)) * 360000 +
                           std::stoll(hhmmss.substr(2, 2)) * 6000 + std::llround(std::stod(hhmmss.substr(4)) * 100);
  EXPECT_EQ(sql(db, "SELECT min(time_us) FROM fixes"), std::to_string(tca_cs * 10000)) << "$PPLTF," << hhmmss;
  EXPECT_EQ(sql(db, "SELECT count(*) FROM events WHERE kind = 'dg_reset'"), "2");  // hourly, 2.5 h
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace plans::system_test
