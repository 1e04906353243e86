// plansctl calibration add / list, run as a separate process against real SQLite files, read back
// with the storage library the daemon loads them with.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "storage/reader.hpp"
#include "storage/schema.hpp"
#include "storage/sqlite.hpp"
#include "storage/writer.hpp"
#include "tests/storage/fixtures.hpp"
#include "run_plansctl.hpp"

namespace {

namespace fs = std::filesystem;
namespace storage = plans::storage;
using namespace std::chrono_literals;
using nlohmann::json;
using storage::CalibrationKind;
using storage::test::TempDir;
using plans::tools_test::Result;

constexpr double kDeg = 3.14159265358979323846 / 180.0;


Result run(const std::vector<std::string>& args) { return plans::tools_test::run_plansctl(args); }

bool has(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

std::vector<std::string> add(const fs::path& db, std::vector<std::string> args) {
  args.insert(args.begin(), {"calibration", "add", "--db", db.string()});
  return args;
}

json list_json(const fs::path& db) {
  const Result r = run({"calibration", "list", "--db", db.string(), "--json"});
  EXPECT_EQ(r.status, 0) << r.err;
  return json::parse(r.out);
}

std::vector<storage::EventRow> events(const fs::path& db) {
  return storage::Reader(db).query_events(std::nullopt, std::nullopt, 1000);
}

TEST(PlansctlCalibration, AddThenListRoundTripsEveryKindInTheRowsUnits) {
  TempDir dir;
  const auto db = dir / "plans.db";
  Result r = run(add(db, {"--kind", "odometer_scale", "--metres-per-pulse", "0.2101", "--method",
                               "survey drive", "--obtained", "2026-01-02T03:04:05Z"}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(has(r.out, "created")) << r.out;  // a missing database is created
  EXPECT_TRUE(has(r.out, "added odometer_scale 0.2101 m/pulse")) << r.out;
  r = run(add(db, {"--kind", "gyro_misalignment", "--deg", "-0.35", "--obtained", "2026-01-03"}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(has(r.out, "created")) << r.out;
  r = run(add(db, {"--kind", "magnetic", "--c0-deg", "0.5", "--a1-deg", "1.25", "--b1-deg", "-0.75",
                        "--a2-deg", "0.125", "--b2-deg", "-0.0625", "--declination-deg", "-13.5", "--method",
                        "calibration circle", "--obtained", "2026-01-04T12:00:00.25+02:00"}));
  ASSERT_EQ(r.status, 0) << r.err;

  // What the daemon loads: radians in the row, the obtained time and method as given.
  const storage::Reader reader(db);
  const auto odo = reader.latest_calibration(CalibrationKind::odometer_scale);
  ASSERT_TRUE(odo);
  EXPECT_EQ(odo->values, std::vector<double>{0.2101});
  EXPECT_EQ(odo->method, "survey drive");
  EXPECT_EQ(storage::iso8601(odo->obtained), "2026-01-02T03:04:05.000000Z");
  const auto gyro = reader.latest_calibration(CalibrationKind::gyro_misalignment);
  ASSERT_TRUE(gyro);
  ASSERT_EQ(gyro->values.size(), 1u);
  EXPECT_DOUBLE_EQ(gyro->values[0], -0.35 * kDeg);
  EXPECT_EQ(gyro->method, "entered");  // the default
  EXPECT_EQ(storage::iso8601(gyro->obtained), "2026-01-03T00:00:00.000000Z");
  const auto mag = reader.latest_calibration(CalibrationKind::magnetic);
  ASSERT_TRUE(mag);
  const std::vector<double> mag_deg{0.5, 1.25, -0.75, 0.125, -0.0625, -13.5};
  ASSERT_EQ(mag->values.size(), mag_deg.size());
  for (std::size_t i = 0; i < mag_deg.size(); ++i) EXPECT_DOUBLE_EQ(mag->values[i], mag_deg[i] * kDeg) << i;
  EXPECT_EQ(storage::iso8601(mag->obtained), "2026-01-04T10:00:00.250000Z");

  const json j = list_json(db);
  EXPECT_EQ(j["database"], db.string());
  ASSERT_EQ(j["history"].size(), 3u);
  // Newest obtained first.
  EXPECT_EQ(j["history"][0]["kind"], "magnetic");
  EXPECT_EQ(j["history"][1]["kind"], "gyro_misalignment");
  EXPECT_EQ(j["history"][2]["kind"], "odometer_scale");
  const json& m = j["latest"]["magnetic"];
  EXPECT_EQ(m["id"], 3);
  EXPECT_EQ(m["method"], "calibration circle");
  EXPECT_EQ(m["obtained"], "2026-01-04T10:00:00.250000Z");
  const char* keys[] = {"c0_deg", "a1_deg", "b1_deg", "a2_deg", "b2_deg", "declination_deg"};
  for (std::size_t i = 0; i < mag_deg.size(); ++i) {
    EXPECT_NEAR(m[keys[i]].get<double>(), mag_deg[i], 1e-12) << keys[i];
    EXPECT_DOUBLE_EQ(m["values"][i].get<double>(), mag->values[i]) << i;
  }
  EXPECT_DOUBLE_EQ(j["latest"]["odometer_scale"]["metres_per_pulse"].get<double>(), 0.2101);
  EXPECT_EQ(j["latest"]["odometer_scale"]["method"], "survey drive");
  EXPECT_NEAR(j["latest"]["gyro_misalignment"]["misalignment_deg"].get<double>(), -0.35, 1e-12);

  // One "calibration entered" event per add, naming what was entered.
  const auto ev = events(db);
  ASSERT_EQ(ev.size(), 3u);
  for (const auto& e : ev) EXPECT_EQ(e.kind, storage::EventKind::calibration);
  EXPECT_EQ(ev[0].detail.rfind("calibration entered: odometer_scale 0.2101 m/pulse", 0), 0u) << ev[0].detail;
  EXPECT_TRUE(has(ev[0].detail, "survey drive")) << ev[0].detail;
  EXPECT_EQ(ev[1].detail.rfind("calibration entered: gyro_misalignment -0.35°", 0), 0u) << ev[1].detail;
  EXPECT_EQ(ev[2].detail.rfind("calibration entered: magnetic c0 0.5° a1 1.25°", 0), 0u) << ev[2].detail;
}

TEST(PlansctlCalibration, ObtainedDefaultsToNow) {
  TempDir dir;
  const auto db = dir / "plans.db";
  const auto before = std::chrono::floor<std::chrono::seconds>(std::chrono::system_clock::now());
  const Result r = run(add(db, {"--kind", "gyro_misalignment", "--deg", "1"}));
  const auto after = std::chrono::system_clock::now();
  ASSERT_EQ(r.status, 0) << r.err;
  const auto row = storage::Reader(db).latest_calibration(CalibrationKind::gyro_misalignment);
  ASSERT_TRUE(row);
  EXPECT_GE(row->obtained, before);
  EXPECT_LE(row->obtained, after);
  EXPECT_EQ(row->method, "entered");
  const auto ev = events(db);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_GE(ev[0].time, before);  // the event is when it was entered
  EXPECT_LE(ev[0].time, after);
}

TEST(PlansctlCalibration, TheLatestObtainedWinsNotTheLastEntered) {
  TempDir dir;
  const auto db = dir / "plans.db";
  auto scale = [&](const char* m, const char* obtained) {
    return run(add(db, {"--kind", "odometer_scale", "--metres-per-pulse", m, "--obtained", obtained}));
  };
  ASSERT_EQ(scale("0.2094", "2026-01-01T00:00:00Z").status, 0);
  Result r = scale("0.2101", "2026-02-01T00:00:00Z");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(has(r.out, "plansd loads it")) << r.out;
  EXPECT_EQ(r.err, "");
  r = scale("0.2000", "2025-12-01T00:00:00Z");  // entered last, obtained first
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(has(r.err, "stays the latest")) << r.err;
  EXPECT_TRUE(has(r.err, "0.2101 m/pulse")) << r.err;

  const auto latest = storage::Reader(db).latest_calibration(CalibrationKind::odometer_scale);
  ASSERT_TRUE(latest);
  EXPECT_EQ(latest->values, std::vector<double>{0.2101});
  const json j = list_json(db);
  EXPECT_DOUBLE_EQ(j["latest"]["odometer_scale"]["metres_per_pulse"].get<double>(), 0.2101);
  EXPECT_EQ(j["latest"]["odometer_scale"]["id"], 2);
  ASSERT_EQ(j["history"].size(), 3u);
  EXPECT_EQ(j["history"][0]["id"], 2);
  EXPECT_EQ(j["history"][1]["id"], 1);
  EXPECT_EQ(j["history"][2]["id"], 3);
  EXPECT_TRUE(j["latest"]["magnetic"].is_null());
  EXPECT_TRUE(j["latest"]["gyro_misalignment"].is_null());

  // At the same obtained time the later entry wins, as in storage::Reader.
  ASSERT_EQ(scale("0.2102", "2026-02-01T00:00:00Z").status, 0);
  EXPECT_EQ(storage::Reader(db).latest_calibration(CalibrationKind::odometer_scale)->values,
            std::vector<double>{0.2102});
  EXPECT_EQ(list_json(db)["latest"]["odometer_scale"]["id"], 4);
}

TEST(PlansctlCalibration, TheTableShowsTheLatestOfEachKindAndTheHistory) {
  TempDir dir;
  const auto db = dir / "plans.db";
  ASSERT_EQ(run(add(db, {"--kind", "odometer_scale", "--metres-per-pulse", "0.2094", "--obtained",
                              "2026-01-01T00:00:00Z"}))
                .status,
            0);
  ASSERT_EQ(run(add(db, {"--kind", "odometer_scale", "--metres-per-pulse", "0.2101", "--method",
                              "survey drive", "--obtained", "2026-02-01T00:00:00Z"}))
                .status,
            0);
  const Result r = run({"calibration", "list", "--db", db.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto latest = r.out.find("latest of each kind");
  const auto history = r.out.find("history, newest first: 2 calibrations");
  ASSERT_NE(latest, std::string::npos) << r.out;
  ASSERT_NE(history, std::string::npos) << r.out;
  const std::string top = r.out.substr(latest, history - latest);
  EXPECT_TRUE(has(top, "magnetic           none")) << top;
  EXPECT_TRUE(has(top, "gyro_misalignment  none")) << top;
  EXPECT_TRUE(has(top, "odometer_scale     0.2101 m/pulse  obtained 2026-02-01T00:00:00Z (survey drive)")) << top;
  EXPECT_FALSE(has(top, "0.2094")) << top;
  const std::string rest = r.out.substr(history);
  EXPECT_LT(rest.find("0.2101"), rest.find("0.2094")) << rest;  // newest first
}

TEST(PlansctlCalibration, BadInputExits2NamingTheOptionAndWritesNothing) {
  struct Case {
    std::vector<std::string> args;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {{"--metres-per-pulse", "0.2"}, "--kind is required (one of magnetic, odometer_scale, gyro_misalignment)"},
      {{"--kind", "odometer"}, "--kind: unknown kind 'odometer' (known: magnetic, odometer_scale, gyro_misalignment)"},
      {{"--kind", "odometer_scale"}, "--metres-per-pulse is required"},
      {{"--kind", "odometer_scale", "--metres-per-pulse", "0"}, "--metres-per-pulse: 0 must be > 0"},
      {{"--kind", "odometer_scale", "--metres-per-pulse", "-0.2"}, "--metres-per-pulse: -0.2 must be > 0"},
      {{"--kind", "odometer_scale", "--metres-per-pulse", "209.4"}, "--metres-per-pulse: 209.4 m/pulse is outside"},
      {{"--kind", "odometer_scale", "--metres-per-pulse", "0.00001"}, "--metres-per-pulse: 0.00001 m/pulse is outside"},
      {{"--kind", "odometer_scale", "--metres-per-pulse", "0.2m"}, "--metres-per-pulse: '0.2m' is not a number"},
      {{"--kind", "odometer_scale", "--metres-per-pulse", "0.2", "--deg", "1"},
       "--deg does not apply to --kind odometer_scale (it takes --metres-per-pulse)"},
      {{"--kind", "gyro_misalignment", "--deg", "nan"}, "--deg: 'nan' is not a number"},
      {{"--kind", "gyro_misalignment", "--deg", "inf"}, "--deg: 'inf' is not a number"},
      {{"--kind", "gyro_misalignment", "--deg", "181"}, "--deg: 181 is outside [-180, 180]"},
      {{"--kind", "gyro_misalignment"}, "--deg is required"},
      {{"--kind", "gyro_misalignment", "--deg", "1", "--c0-deg", "1"},
       "--c0-deg does not apply to --kind gyro_misalignment"},
      {{"--kind", "magnetic", "--c0-deg", "0", "--a1-deg", "0", "--b1-deg", "0", "--a2-deg", "0", "--b2-deg", "0"},
       "--declination-deg is required"},
      {{"--kind", "magnetic", "--c0-deg", "0", "--a1-deg", "0", "--b1-deg", "nan", "--a2-deg", "0", "--b2-deg", "0",
        "--declination-deg", "0"},
       "--b1-deg: 'nan' is not a number"},
      // 1 + d′(θ) = 1 + 2·a2·cos 2θ falls to 1 − 2·25° = 0.127 (rad): a curve with no unique inverse.
      {{"--kind", "magnetic", "--c0-deg", "0", "--a1-deg", "0", "--b1-deg", "0", "--a2-deg", "25", "--b2-deg", "0",
        "--declination-deg", "0"},
       "the deviation curve is too steep"},
      {{"--kind", "magnetic", "--c0-deg", "0", "--a1-deg", "0", "--b1-deg", "0", "--a2-deg", "0", "--b2-deg", "0",
        "--declination-deg", "0", "--metres-per-pulse", "0.2"},
       "--metres-per-pulse does not apply to --kind magnetic (it takes --c0-deg, --a1-deg, --b1-deg, --a2-deg, "
       "--b2-deg, --declination-deg)"},
      {{"--kind", "gyro_misalignment", "--deg", "1", "--obtained", "2026-01-02T03:04:05"},
       "--obtained: '2026-01-02T03:04:05' is not an ISO 8601 time with a zone"},
      {{"--kind", "gyro_misalignment", "--deg", "1", "--obtained", "2026-02-30"}, "--obtained: '2026-02-30'"},
      {{"--kind", "gyro_misalignment", "--deg", "1", "--obtained", "2999-01-01T00:00:00Z"},
       "--obtained: 2999-01-01T00:00:00Z is in the future"},
      {{"--kind", "gyro_misalignment", "--deg", "1", "--method", ""}, "--method: expected a description"},
      {{"--kind", "gyro_misalignment", "--deg", "1", "--method", "line 1\nline 2"}, "--method: control characters"},
      {{"--kind", "gyro_misalignment", "--deg", "1", "--colour", "red"}, "unknown option '--colour'"},
      {{"--kind", "gyro_misalignment", "--deg", "1", "extra"}, "unexpected argument 'extra'"},
  };
  TempDir dir;
  const auto db = dir / "plans.db";
  for (const auto& c : cases) {
    const Result r = run(add(db, c.args));
    EXPECT_EQ(r.status, 2) << c.needle << "\n" << r.err;
    EXPECT_TRUE(has(r.err, c.needle)) << "expected: " << c.needle << "\nstderr: " << r.err;
    EXPECT_TRUE(has(r.err, "(see 'plansctl calibration --help')")) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_FALSE(fs::exists(db)) << "bad input must be refused before the database is touched: " << c.needle;
  }
  const std::vector<std::pair<std::vector<std::string>, std::string>> usage = {
      {{"calibration"}, "expected 'list' or 'add'"},
      {{"calibration", "remove"}, "unknown subcommand 'remove' (expected 'list' or 'add')"},
      {{"calibration", "list", "--db", db.string(), "--kind", "magnetic"}, "unknown option '--kind'"},
      {{"calibration", "list", "--db", ""}, "--db: expected a file, got ''"},
  };
  for (const auto& [args, needle] : usage) {
    const Result r = run(args);
    EXPECT_EQ(r.status, 2) << needle;
    EXPECT_TRUE(has(r.err, needle)) << "expected: " << needle << "\nstderr: " << r.err;
  }
}

TEST(PlansctlCalibration, AFileThatIsNotAPlansDatabaseIsRefusedAndLeftAsItIs) {
  TempDir dir;
  const auto check = [&](const fs::path& file, const std::string& reason) {
    const std::string before = storage::test::read_file(file);
    const auto mtime = fs::last_write_time(file);
    Result r = run(add(file, {"--kind", "gyro_misalignment", "--deg", "1"}));
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_TRUE(has(r.err, file.string() + ": " + reason)) << r.err;
    EXPECT_TRUE(has(r.err, "the file is left as it is")) << r.err;
    r = run({"calibration", "list", "--db", file.string()});
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_TRUE(has(r.err, file.string())) << r.err;
    EXPECT_EQ(storage::test::read_file(file), before) << file;
    EXPECT_EQ(fs::last_write_time(file), mtime) << file;
    EXPECT_FALSE(fs::exists(file.string() + "-wal")) << file;
    EXPECT_FALSE(fs::exists(file.string() + "-shm")) << file;
    // Nothing moved aside either: the operator decides what to do with it.
    int entries = 0;
    for (const auto& e : fs::directory_iterator(dir.path())) {
      if (e.path().filename().string().rfind(file.filename().string(), 0) == 0) ++entries;
    }
    EXPECT_EQ(entries, 1) << file;
  };

  std::string garbage;
  for (int i = 0; i < 8192; ++i) garbage.push_back(static_cast<char>((i * 7919 + 13) % 251));
  storage::test::write_file(dir / "garbage.db", garbage);
  check(dir / "garbage.db", "not an SQLite database");

  // An SQLite file of another program: tables, but no PLANS schema version.
  {
    auto other = storage::Database::open(dir / "other.db", storage::OpenMode::read_write_create);
    other.exec("CREATE TABLE notes (text TEXT); INSERT INTO notes VALUES ('keep me');");
  }
  check(dir / "other.db", "not a PLANS database");

  // A PLANS database from a newer program.
  {
    auto newer = storage::open_or_create(dir / "newer.db");
    newer.db.exec("PRAGMA user_version = " + std::to_string(storage::kSchemaVersion + 1));
    newer.db.exec("PRAGMA journal_mode = DELETE");  // no -wal/-shm left beside it
  }
  check(dir / "newer.db", "schema version " + std::to_string(storage::kSchemaVersion + 1) + " is newer");
}

TEST(PlansctlCalibration, ListingAMissingDatabaseFailsAndCreatesNothing) {
  TempDir dir;
  const auto db = dir / "none.db";
  const Result r = run({"calibration", "list", "--db", db.string()});
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(has(r.err, db.string() + ": cannot read the database")) << r.err;
  EXPECT_FALSE(fs::exists(db));
}

TEST(PlansctlCalibration, AddsWhilePlansdsWriterHasTheDatabaseOpen) {
  TempDir dir;
  const auto db = dir / "plans.db";
  storage::WriterOptions o;
  o.database = db;
  o.sync_interval = 20ms;
  storage::Writer writer(o);
  for (int i = 0; i < 100; ++i) writer.push(storage::test::track_row(i, storage::test::utc_s(i)));
  ASSERT_TRUE(writer.flush(10s));

  const Result r = run(add(db, {"--kind", "odometer_scale", "--metres-per-pulse", "0.2101"}));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(has(r.out, "created")) << r.out;

  for (int i = 100; i < 200; ++i) writer.push(storage::test::track_row(i, storage::test::utc_s(i)));
  ASSERT_TRUE(writer.flush(10s));
  const auto status = writer.status();
  EXPECT_TRUE(status.ok) << status.fault_detail;
  EXPECT_EQ(status.recreations, 0u);  // the file was not replaced under the daemon
  const storage::Reader reader(db);
  EXPECT_EQ(reader.track_count(), 200);
  const auto row = reader.latest_calibration(CalibrationKind::odometer_scale);
  ASSERT_TRUE(row);
  EXPECT_EQ(row->values, std::vector<double>{0.2101});
}

TEST(PlansctlCalibration, AWriteLockHeldTooLongFailsAndWritesNothing) {
  TempDir dir;
  const auto db = dir / "plans.db";
  auto opened = storage::open_or_create(db);
  {
    storage::Transaction hold(opened.db);  // BEGIN IMMEDIATE: the write lock, as a long commit would
    const auto start = std::chrono::steady_clock::now();
    const Result r = run(add(db, {"--kind", "gyro_misalignment", "--deg", "1"}));
    const auto waited = std::chrono::steady_clock::now() - start;
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_TRUE(has(r.err, "held the write lock")) << r.err;
    EXPECT_TRUE(has(r.err, "nothing was written")) << r.err;
    EXPECT_GE(waited, 1500ms);  // it waited for the lock (2 s busy timeout) before giving up
  }
  EXPECT_FALSE(storage::Reader(db).latest_calibration(CalibrationKind::gyro_misalignment));
  EXPECT_TRUE(events(db).empty());
}

TEST(PlansctlCalibration, HelpDescribesBothSubcommands) {
  TempDir dir;
  Result r = run({"calibration", "--help"});
  EXPECT_EQ(r.status, 0);
  for (const char* needle : {"calibration list", "calibration add", "--metres-per-pulse", "--deg", "--c0-deg",
                             "--declination-deg", "--method", "--obtained", "/var/lib/plans/plans.db"}) {
    EXPECT_TRUE(has(r.out, needle)) << needle;
  }
  r = run({"calibration", "add", "--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_TRUE(has(r.out, "--metres-per-pulse"));
  r = run({"--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_TRUE(has(r.out, "calibration")) << r.out;
}

}  // namespace
