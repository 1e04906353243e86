// GET /api/v1/track as a user meets it: a simulated drive (plans-sim record) stored by
// `plansd --replay --db`, then plansd live on the same database, with no inputs, serving the stored
// track. The points are the database's rows; since/until bound them; limit pages them and following
// next_since visits every row once, in time order; bad parameters are JSON errors with a 4xx.
#include <cmath>
#include <limits>
#include <sstream>

#include "tests/system/plansd_process.hpp"

namespace plans::system_test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;

// One track row as the database holds it, read with sqlite3 (not through the product's reader).
struct Row {
  long long time_us = 0;  // UTC, µs since 1970
  double lat_deg = 0, lon_deg = 0, height_m = 0, heading_deg = 0, speed_mps = 0, sigma_north_m = 0,
         sigma_east_m = 0;
};

double real_or_nan(const std::string& s) {  // NaN is stored as NULL, which prints as ""
  return s.empty() ? std::numeric_limits<double>::quiet_NaN() : std::stod(s);
}

std::vector<Row> db_rows(const fs::path& db) {
  // 17 significant digits read back to the same double.
  const auto r = run({"sqlite3", "-readonly", "-separator", ",", db.string(),
                      "SELECT time_us, printf('%!.17g', lat_deg), printf('%!.17g', lon_deg), "
                      "printf('%!.17g', height_m), printf('%!.17g', heading_deg), printf('%!.17g', speed_mps), "
                      "printf('%!.17g', sigma_north_m), printf('%!.17g', sigma_east_m) "
                      "FROM track ORDER BY time_us, id"});
  std::vector<Row> rows;
  std::istringstream in(r.output);
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string x; std::getline(s, x, ',');) f.push_back(x);
    if (line.back() == ',') f.emplace_back();
    if (f.size() != 8) throw std::runtime_error("sqlite3: " + line);
    rows.push_back({std::stoll(f[0]), real_or_nan(f[1]), real_or_nan(f[2]), real_or_nan(f[3]), real_or_nan(f[4]),
                    real_or_nan(f[5]), real_or_nan(f[6]), real_or_nan(f[7])});
  }
  return rows;
}

// ISO 8601 UTC with `decimals` digits of seconds, truncated: how the API writes a time.
std::string iso(long long us, int decimals) {
  using namespace std::chrono;
  const sys_time<microseconds> t{microseconds(us)};
  const auto day = floor<days>(t);
  const year_month_day ymd{day};
  const hh_mm_ss<microseconds> hms{t - day};
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02u-%02uT%02d:%02d:%02d.%06lld", static_cast<int>(ymd.year()),
                static_cast<unsigned>(ymd.month()), static_cast<unsigned>(ymd.day()),
                static_cast<int>(hms.hours().count()), static_cast<int>(hms.minutes().count()),
                static_cast<int>(hms.seconds().count()), static_cast<long long>(hms.subseconds().count()));
  std::string s = buf;
  s.resize(s.size() - static_cast<std::size_t>(6 - decimals));
  if (decimals == 0) s.pop_back();  // the '.'
  return s + "Z";
}

double number(const json& j) {  // the API writes a NaN as null
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}
void expect_same(double api, double db, const char* what, std::size_t i) {
  if (std::isnan(db)) {
    EXPECT_TRUE(std::isnan(api)) << what << " of row " << i;
  } else {
    EXPECT_DOUBLE_EQ(api, db) << what << " of row " << i;
  }
}
// The point is the row.
void expect_point_is_row(const json& p, const Row& r, std::size_t i) {
  EXPECT_EQ(p["time"], iso(r.time_us, 3)) << "row " << i;
  expect_same(number(p["lat_deg"]), r.lat_deg, "lat_deg", i);
  expect_same(number(p["lon_deg"]), r.lon_deg, "lon_deg", i);
  expect_same(number(p["height_m"]), r.height_m, "height_m", i);
  expect_same(number(p["heading_deg"]), r.heading_deg, "heading_deg", i);
  expect_same(number(p["speed_mps"]), r.speed_mps, "speed_mps", i);
  expect_same(number(p["sigma_north_m"]), r.sigma_north_m, "sigma_north_m", i);
  expect_same(number(p["sigma_east_m"]), r.sigma_east_m, "sigma_east_m", i);
  EXPECT_EQ(p.size(), 8u) << p.dump();
}

struct Reply {
  int status = 0;
  std::string content_type;
  json body;
};
Reply get(int port, const std::string& target) {
  httplib::Client c("127.0.0.1", port);
  c.set_connection_timeout(2, 0);
  c.set_read_timeout(10, 0);
  Reply out;
  const auto r = c.Get(target.c_str());
  if (!r) return out;
  log_exchange("GET", target, r->status, r->get_header_value("Content-Type"), r->body);
  out.status = r->status;
  out.content_type = r->get_header_value("Content-Type");
  out.body = json::parse(r->body, nullptr, false);
  return out;
}

// A simulated drive, stored by plansd --replay, then served by plansd live from the same file. Once
// per test program (ctest runs every test in its own).
class PlansdTrack : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(temp_dir("track"));
    db_ = new fs::path(*dir_ / "plans.db");
    const auto session = *dir_ / "session";
    const auto rec = run({PLANS_SIM, "record", "--scenario", "gnss-windows-gc-65n", "--hours", "0.1", "--out",
                          session.string(), "--seed", "11"});
    ASSERT_EQ(rec.status, 0) << rec.output;
    // With the default retention (30 days): it counts from the newest track time stored, so the
    // drive, dated 2026-07-02, is kept whole although the wall clock is months later.
    const auto replay = run({PLANSD, "--replay", session.string(), "--db", db_->string()});
    ASSERT_EQ(replay.status, 0) << replay.output;
    rows_ = new std::vector<Row>(db_rows(*db_));
    port_ = free_port();
    write_file(*dir_ / "live.toml", "[can]\nenabled = false\n[receiver]\ndevice = \"\"\n[api]\nlisten = \"127.0.0.1:" +
                                        std::to_string(port_) + "\"\n[storage]\ndatabase = \"" + db_->string() +
                                        "\"\n");  // default retention: the drive is the newest data, kept
    plansd_ = new Plansd(PLANSD, {"--config", (*dir_ / "live.toml").string()});
    ASSERT_TRUE(plansd_->wait_for("plansd started")) << plansd_->log();
  }
  static void TearDownTestSuite() {
    if (plansd_) {
      EXPECT_EQ(plansd_->stop(), 0) << plansd_->log();
    }
    delete plansd_;
    delete rows_;
    if (dir_) fs::remove_all(*dir_);
    delete db_;
    delete dir_;
  }
  void SetUp() override {
    ASSERT_TRUE(plansd_ && rows_) << "the suite's set-up failed";
    // A drive of 6 min, one row a second from the first GNSS fix on (UTC comes with it).
    ASSERT_GT(rows_->size(), 300u);
    ASSERT_LT(rows_->size(), 1000u);  // under the default limit
    ASSERT_EQ(sql_distinct_times(), rows_->size()) << "two rows with one time: the cursor would repeat one";
  }
  void TearDown() override {
    // The live daemon (no inputs, no UTC) adds no track rows: the file is the replay's throughout.
    EXPECT_EQ(db_rows(*db_).size(), rows_->size());
  }
  static std::size_t sql_distinct_times() {
    const auto r = run({"sqlite3", "-readonly", db_->string(), "SELECT count(DISTINCT time_us) FROM track"});
    return static_cast<std::size_t>(std::stoull(r.output));
  }
  static const std::vector<Row>& rows() { return *rows_; }
  // The rows from index `from` to `to`, inclusive.
  static std::vector<Row> slice(std::size_t from, std::size_t to) {
    return {rows_->begin() + static_cast<std::ptrdiff_t>(from), rows_->begin() + static_cast<std::ptrdiff_t>(to) + 1};
  }
  static void expect_points_are(const json& body, const std::vector<Row>& expected) {
    ASSERT_TRUE(body.contains("points")) << body.dump();
    ASSERT_EQ(body["points"].size(), expected.size());
    EXPECT_EQ(body["count"], expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) expect_point_is_row(body["points"][i], expected[i], i);
  }
  static std::string at(std::size_t i) { return iso(rows()[i].time_us, 6); }

  static inline fs::path* dir_ = nullptr;
  static inline fs::path* db_ = nullptr;
  static inline std::vector<Row>* rows_ = nullptr;
  static inline Plansd* plansd_ = nullptr;
  static inline int port_ = 0;
};

TEST_F(PlansdTrack, ThePointsAreTheDatabaseRowsOldestFirst) {
  const Reply all = get(port_, "/api/v1/track");  // the default limit, 1000, holds them all
  ASSERT_EQ(all.status, 200) << all.body.dump();
  EXPECT_EQ(all.content_type, "application/json");
  expect_points_are(all.body, rows());
  EXPECT_FALSE(all.body.contains("next_since")) << "a page that holds every row has no next page";
  const Reply max = get(port_, "/api/v1/track?limit=10000");
  ASSERT_EQ(max.status, 200) << max.body.dump();
  expect_points_are(max.body, rows());
}

TEST_F(PlansdTrack, SinceAndUntilBoundThePointsInclusively) {
  const std::size_t n = rows().size();
  Reply r = get(port_, "/api/v1/track?since=" + at(20) + "&until=" + at(60));
  ASSERT_EQ(r.status, 200) << r.body.dump();
  expect_points_are(r.body, slice(20, 60));
  r = get(port_, "/api/v1/track?since=" + at(100));
  expect_points_are(r.body, slice(100, n - 1));
  r = get(port_, "/api/v1/track?until=" + at(40));
  expect_points_are(r.body, slice(0, 40));
  r = get(port_, "/api/v1/track?since=" + at(33) + "&until=" + at(33));
  expect_points_are(r.body, slice(33, 33));
  // One microsecond past a row leaves it out, on either side.
  r = get(port_, "/api/v1/track?since=" + iso(rows()[20].time_us + 1, 6) + "&until=" + iso(rows()[60].time_us - 1, 6));
  expect_points_are(r.body, slice(21, 59));
  // The same instant with an offset (%2B: a '+' in a query is a space), and a bare date (midnight UTC).
  const long long t = rows()[50].time_us;
  const std::string plus2 = iso(t + 2LL * 3600 * 1'000'000, 6);
  r = get(port_, "/api/v1/track?since=" + plus2.substr(0, plus2.size() - 1) + "%2B02:00");
  ASSERT_EQ(r.status, 200) << r.body.dump();
  expect_points_are(r.body, slice(50, n - 1));
  r = get(port_, "/api/v1/track?since=" + iso(rows()[0].time_us, 0).substr(0, 10));
  expect_points_are(r.body, rows());
  // Nothing in range: an empty page, not an error.
  r = get(port_, "/api/v1/track?since=" + iso(rows().back().time_us + 1, 6));
  ASSERT_EQ(r.status, 200) << r.body.dump();
  expect_points_are(r.body, {});
  EXPECT_FALSE(r.body.contains("next_since"));
  r = get(port_, "/api/v1/track?until=2000-01-01T00:00:00Z");
  expect_points_are(r.body, {});
}

// Follows next_since from `first` until a page comes without it; the points of every page in order.
std::vector<json> follow(int port, const std::string& first, int limit, std::size_t& pages) {
  std::vector<json> points;
  std::string target = first;
  pages = 0;
  for (;;) {
    const Reply r = get(port, target);
    EXPECT_EQ(r.status, 200) << target << ": " << r.body.dump();
    if (r.status != 200 || ++pages > 1000) break;
    EXPECT_LE(r.body["points"].size(), static_cast<std::size_t>(limit));
    EXPECT_EQ(r.body["count"], r.body["points"].size());
    for (const auto& p : r.body["points"]) points.push_back(p);
    if (!r.body.contains("next_since")) break;
    // A page that points to another is full.
    EXPECT_EQ(r.body["points"].size(), static_cast<std::size_t>(limit)) << target;
    const std::string next = r.body["next_since"].get<std::string>();
    const auto since = target.find("since=");
    const auto amp = target.find('&', since == std::string::npos ? 0 : since);
    if (since == std::string::npos) {
      target += (target.find('?') == std::string::npos ? "?" : "&") + std::string("since=") + next;
    } else {
      target = target.substr(0, since) + "since=" + next + (amp == std::string::npos ? "" : target.substr(amp));
    }
  }
  return points;
}

TEST_F(PlansdTrack, FollowingNextSinceVisitsEveryRowOnceInTimeOrder) {
  const std::size_t n = rows().size();
  std::size_t pages = 0;
  std::vector<json> points = follow(port_, "/api/v1/track?limit=7", 7, pages);
  EXPECT_EQ(pages, (n + 6) / 7);
  ASSERT_EQ(points.size(), n);
  for (std::size_t i = 0; i < n; ++i) expect_point_is_row(points[i], rows()[i], i);
  // The cursor is the time of the first row not returned, to the microsecond.
  const Reply first = get(port_, "/api/v1/track?limit=7");
  EXPECT_EQ(first.body["next_since"], at(7));
  // Within bounds, with the bound kept on every page: rows 10..100, nine at a time.
  points = follow(port_, "/api/v1/track?since=" + at(10) + "&until=" + at(100) + "&limit=9", 9, pages);
  EXPECT_EQ(pages, 11u);  // 91 rows
  ASSERT_EQ(points.size(), 91u);
  const auto expected = slice(10, 100);
  for (std::size_t i = 0; i < expected.size(); ++i) expect_point_is_row(points[i], expected[i], i);
  // A limit that divides the rows exactly: the last full page says nothing more lies ahead.
  const Reply exact = get(port_, "/api/v1/track?since=" + at(0) + "&until=" + at(9) + "&limit=10");
  expect_points_are(exact.body, slice(0, 9));
  EXPECT_FALSE(exact.body.contains("next_since")) << exact.body.dump();
}

TEST_F(PlansdTrack, BadParametersAreJsonErrorsThatNameTheParameter) {
  const std::string t0 = at(10), t1 = at(20);
  const std::vector<std::pair<std::string, std::string>> bad{
      {"since=yesterday", "since: 'yesterday' is not an ISO 8601 time"},
      {"since=2026-07-02T00:00:00", "since: '2026-07-02T00:00:00' is not an ISO 8601 time with a zone"},
      {"until=2026-02-30T00:00:00Z", "until: '2026-02-30T00:00:00Z'"},
      {"since=", "since: ''"},
      {"limit=0", "limit: '0' is not an integer in 1..10000"},
      {"limit=-5", "limit: '-5' is not an integer in 1..10000"},
      {"limit=10001", "limit: '10001' is not an integer in 1..10000"},
      {"limit=99999999999999999999", "limit: '99999999999999999999'"},
      {"limit=ten", "limit: 'ten'"},
      {"limit=2.5", "limit: '2.5'"},
      {"limit=", "limit: ''"},
      {"since=" + t1 + "&until=" + t0, "since (" + t1 + ") is after until (" + t0 + ")"},
      {"from=" + t0, "unknown parameter 'from' (expected since, until, limit or smoothed)"},
      {"smoothed=1", "smoothed: '1' is not true or false"},
      {"limit=5&limit=6", "parameter 'limit' given more than once"},
  };
  for (const auto& [query, message] : bad) {
    const Reply r = get(port_, "/api/v1/track?" + query);
    EXPECT_EQ(r.status, 400) << query;
    EXPECT_EQ(r.content_type, "application/json") << query;
    ASSERT_TRUE(r.body.is_object() && r.body.contains("error") && r.body["error"].is_string())
        << query << ": " << r.body.dump();
    EXPECT_EQ(r.body.size(), 1u) << query << ": " << r.body.dump();
    EXPECT_NE(r.body["error"].get<std::string>().find(message), std::string::npos)
        << query << ": " << r.body["error"];
  }
  // Other methods and paths: JSON errors too.
  httplib::Client c("127.0.0.1", port_);
  const auto post = c.Post("/api/v1/track", "", "application/json");
  ASSERT_TRUE(post);
  log_exchange("POST", "/api/v1/track", post->status, post->get_header_value("Content-Type"), post->body);
  EXPECT_EQ(post->status, 405);
  EXPECT_EQ(post->get_header_value("Allow"), "GET, HEAD");
  EXPECT_TRUE(json::parse(post->body, nullptr, false).contains("error")) << post->body;
  const Reply missing = get(port_, "/api/v1/tracks");
  EXPECT_EQ(missing.status, 404);
  EXPECT_TRUE(missing.body.contains("error")) << missing.body.dump();
  // And the daemon is still there, serving.
  EXPECT_EQ(get(port_, "/api/v1/track?limit=1").status, 200);
}

}  // namespace
}  // namespace plans::system_test
