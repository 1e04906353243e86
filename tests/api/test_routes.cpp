#include "api/routes.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "api/time.hpp"
#include "tests/api/fixtures.hpp"

namespace plans::api {
namespace {

using test::sample_snapshot;
using test::sample_time;

// Records what the API asked for, and answers with one point.
class RecordingTrack : public TrackSource {
 public:
  TrackPage query(std::optional<bus::UtcTime> since, std::optional<bus::UtcTime> until, int limit,
                  bool smoothed) const override {
    ++calls;
    last_since = since;
    last_until = until;
    last_limit = limit;
    last_smoothed = smoothed;
    if (fail) throw std::runtime_error("database is locked");
    TrackPage page;
    page.points = test::sample_track(1);
    return page;
  }
  mutable int calls = 0;
  mutable std::optional<bus::UtcTime> last_since, last_until;
  mutable int last_limit = 0;
  mutable bool last_smoothed = false;
  bool fail = false;
};

ApiRequest get(std::string path, std::vector<std::pair<std::string, std::string>> params = {}) {
  return {"GET", std::move(path), std::move(params)};
}

std::string error_of(const ApiReply& r) {
  return r.body.value("error", std::string("<no error key>"));
}

class Routes : public ::testing::Test {
 protected:
  void publish() {
    publisher.publish(std::make_shared<const bus::Snapshot>(sample_snapshot(65.0, 25.0)));
  }
  ApiReply track(std::vector<std::pair<std::string, std::string>> params) {
    return route(get("/api/v1/track", std::move(params)), publisher, &source);
  }
  bus::SnapshotPublisher publisher;
  RecordingTrack source;
};

TEST_F(Routes, BeforeTheFirstSnapshotEverySnapshotEndpointIs503) {
  for (const char* path : {"/api/v1/position", "/api/v1/state", "/api/v1/health"}) {
    const auto r = route(get(path), publisher, nullptr);
    EXPECT_EQ(r.status, 503) << path;
    EXPECT_EQ(error_of(r), "no solution yet") << path;
  }
}

TEST_F(Routes, ServesTheLatestSnapshot) {
  publish();
  auto r = route(get("/api/v1/position"), publisher, nullptr);
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.body, position_json(*publisher.latest()));
  r = route(get("/api/v1/state"), publisher, nullptr);
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.body, state_json(*publisher.latest()));
  r = route(get("/api/v1/health"), publisher, nullptr);
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.body, health_json(*publisher.latest()));
  // A newer snapshot replaces the old one.
  auto next = sample_snapshot(66.0, 25.0);
  publisher.publish(std::make_shared<const bus::Snapshot>(next));
  r = route(get("/api/v1/position"), publisher, nullptr);
  EXPECT_NEAR(r.body["lat_deg"].get<double>(), 66.0, 1e-12);
  // HEAD is GET without the body (the HTTP layer drops it).
  EXPECT_EQ(route({"HEAD", "/api/v1/position", {}}, publisher, nullptr).status, 200);
}

TEST_F(Routes, UnknownPathIs404NamingIt) {
  publish();
  for (const char* path : {"/", "/api/v1", "/api/v1/", "/api/v1/position/", "/api/v2/position",
                           "/api/v1/POSITION", "/api/v1/tracks"}) {
    const auto r = route(get(path), publisher, &source);
    EXPECT_EQ(r.status, 404) << path;
    EXPECT_NE(error_of(r).find(std::string("no such endpoint: ") + path), std::string::npos)
        << error_of(r);
    EXPECT_TRUE(r.allow.empty());
  }
}

TEST_F(Routes, OtherMethodsOnKnownPathsAre405WithAllow) {
  publish();
  for (const char* method : {"POST", "PUT", "DELETE", "PATCH", "OPTIONS"}) {
    for (const char* path : {"/api/v1/position", "/api/v1/track"}) {
      const auto r = route({method, path, {}}, publisher, &source);
      EXPECT_EQ(r.status, 405) << method << " " << path;
      EXPECT_EQ(r.allow, "GET, HEAD");
      EXPECT_NE(error_of(r).find(method), std::string::npos) << error_of(r);
    }
  }
  EXPECT_EQ(source.calls, 0);
  // An unknown path stays 404 whatever the method.
  EXPECT_EQ(route({"POST", "/nope", {}}, publisher, &source).status, 404);
}

TEST_F(Routes, TrackWithoutStorageIs503) {
  const auto r = route(get("/api/v1/track"), publisher, nullptr);
  EXPECT_EQ(r.status, 503);
  EXPECT_EQ(error_of(r), "no track storage configured");
}

TEST_F(Routes, TrackPassesParsedParametersAndDefaults) {
  auto r = track({});
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.body["points"].size(), 1u);
  EXPECT_FALSE(source.last_since.has_value());
  EXPECT_FALSE(source.last_until.has_value());
  EXPECT_EQ(source.last_limit, kDefaultTrackLimit);

  r = track({{"since", "2026-01-02T03:04:05.678901Z"}, {"until", "2026-01-02T05:04:05+01:00"},
             {"limit", "10000"}});
  EXPECT_EQ(r.status, 200) << r.body.dump();
  EXPECT_EQ(source.last_since, sample_time());
  EXPECT_EQ(source.last_until, parse_utc("2026-01-02T04:04:05Z"));
  EXPECT_EQ(source.last_limit, 10000);
  // since == until is a valid (one-instant) window.
  EXPECT_EQ(track({{"since", "2026-01-02T00:00:00Z"}, {"until", "2026-01-02"}}).status, 200);
}

TEST_F(Routes, BadTrackParametersAre400NamingTheParameter) {
  struct Case {
    std::vector<std::pair<std::string, std::string>> params;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {{{"limit", "0"}}, "limit: '0' is not an integer in 1..10000"},
      {{{"limit", "10001"}}, "limit: '10001' is not an integer in 1..10000"},
      {{{"limit", "-5"}}, "limit: '-5'"},
      {{{"limit", "ten"}}, "limit: 'ten'"},
      {{{"limit", "5x"}}, "limit: '5x'"},
      {{{"limit", "2.5"}}, "limit: '2.5'"},
      {{{"limit", ""}}, "limit: ''"},
      {{{"limit", "99999999999999999999"}}, "limit: '99999999999999999999'"},
      {{{"since", "yesterday"}}, "since: 'yesterday' is not an ISO 8601 time"},
      {{{"until", "2026-02-30T00:00:00Z"}}, "until: '2026-02-30T00:00:00Z'"},
      {{{"since", "2026-01-02T03:04:05"}}, "since: '2026-01-02T03:04:05'"},
      {{{"since", "2026-01-03T00:00:00Z"}, {"until", "2026-01-02T00:00:00Z"}},
       "since (2026-01-03T00:00:00.000000Z) is after until (2026-01-02T00:00:00.000000Z)"},
      {{{"limt", "5"}}, "unknown parameter 'limt' (expected since, until, limit or smoothed)"},
      {{{"smoothed", "yes"}}, "smoothed: 'yes' is not true or false"},
      {{{"smoothed", ""}}, "smoothed: '' is not true or false"},
      {{{"smoothed", "true"}, {"smoothed", "false"}}, "parameter 'smoothed' given more than once"},
      {{{"limit", "5"}, {"limit", "6"}}, "parameter 'limit' given more than once"},
  };
  for (const auto& c : cases) {
    const auto r = track(c.params);
    EXPECT_EQ(r.status, 400) << c.needle;
    EXPECT_NE(error_of(r).find(c.needle), std::string::npos) << "error: " << error_of(r);
  }
  EXPECT_EQ(source.calls, 0);  // nothing reached storage
}

TEST_F(Routes, SmoothedTrueAsksForTheSmoothedTrackAndAbsentOrFalseForTheFilters) {
  EXPECT_EQ(track({{"smoothed", "true"}}).status, 200);
  EXPECT_TRUE(source.last_smoothed);
  EXPECT_EQ(track({{"smoothed", "false"}}).status, 200);
  EXPECT_FALSE(source.last_smoothed);
  EXPECT_EQ(track({{"smoothed", "true"}}).status, 200);
  EXPECT_EQ(track({}).status, 200);
  EXPECT_FALSE(source.last_smoothed);
  EXPECT_EQ(source.calls, 4);
}

TEST_F(Routes, AFailingTrackSourceIs500WithItsMessage) {
  source.fail = true;
  const auto r = track({});
  EXPECT_EQ(r.status, 500);
  EXPECT_EQ(error_of(r), "track storage failed: database is locked");
}

TEST(IsApiPath, ExactPathsOnly) {
  EXPECT_TRUE(is_api_path("/api/v1/position"));
  EXPECT_TRUE(is_api_path("/api/v1/state"));
  EXPECT_TRUE(is_api_path("/api/v1/health"));
  EXPECT_TRUE(is_api_path("/api/v1/track"));
  EXPECT_FALSE(is_api_path("/api/v1/track/"));
  EXPECT_FALSE(is_api_path(""));
}

}  // namespace
}  // namespace plans::api

namespace plans::api {
namespace {

TEST(RoutesBeforeTheFilterStarts, PositionAndStateAre503WithTheReasonAndHealthAnswers) {
  bus::SnapshotPublisher pub;
  auto s = std::make_shared<bus::Snapshot>();
  s->problems = {"no start position: waiting for a fix"};
  pub.publish(s);
  const auto p = route({"GET", "/api/v1/position", {}}, pub, nullptr);
  EXPECT_EQ(p.status, 503);
  EXPECT_EQ(p.body["error"], "no solution yet: no start position: waiting for a fix");
  EXPECT_EQ(route({"GET", "/api/v1/state", {}}, pub, nullptr).status, 503);
  const auto h = route({"GET", "/api/v1/health", {}}, pub, nullptr);
  EXPECT_EQ(h.status, 200);
  EXPECT_EQ(h.body["status"], "fault");
}

}  // namespace
}  // namespace plans::api

namespace plans::api {
namespace {

// Two fixes and three events in memory; answers the first `limit` with the next one's time.
class MemoryRecords : public RecordSource {
 public:
  FixPage query_fixes(std::optional<bus::UtcTime> since, std::optional<bus::UtcTime>, int limit) const override {
    last_since = since;
    FixPage page;
    for (int i = 0; i < 2; ++i) {
      FixRecord f{sample_time() + std::chrono::seconds(i), i ? "transit" : "gnss", 65.0, 25.0, 50.0,
                  i ? 3.0 : std::numeric_limits<double>::quiet_NaN(), 1.0, 0.5, i == 0, i == 0 ? "" : "outside the 5-sigma gate"};
      if (static_cast<int>(page.items.size()) == limit) {
        page.next_since = f.time;
        break;
      }
      page.items.push_back(f);
    }
    return page;
  }
  EventPage query_events(std::optional<bus::UtcTime>, std::optional<bus::UtcTime>, int limit) const override {
    if (fail) throw std::runtime_error("disk I/O error");
    EventPage page;
    for (int i = 0; i < 3 && i < limit; ++i) page.items.push_back({sample_time(), "restart", "plansd started"});
    if (limit < 3) page.next_since = sample_time();
    return page;
  }
  mutable std::optional<bus::UtcTime> last_since;
  bool fail = false;
};

TEST(RecordRoutes, FixesAndEventsArePagedLikeTheTrackWithNullForUnknownNumbers) {
  bus::SnapshotPublisher publisher;  // no snapshot needed: the record is not the solution
  MemoryRecords records;
  auto r = route(get("/api/v1/fixes", {{"limit", "1"}, {"since", "2026-01-02T00:00:00Z"}}), publisher, nullptr, &records);
  ASSERT_EQ(r.status, 200) << r.body.dump();
  ASSERT_EQ(r.body["fixes"].size(), 1u);
  EXPECT_EQ(r.body["count"], 1);
  EXPECT_EQ(r.body["fixes"][0]["source"], "gnss");
  EXPECT_TRUE(r.body["fixes"][0]["innovation_north_m"].is_null());
  EXPECT_EQ(r.body["fixes"][0]["accepted"], true);
  EXPECT_EQ(r.body["next_since"], format_utc(sample_time() + std::chrono::seconds(1), 6));
  ASSERT_TRUE(records.last_since);
  EXPECT_EQ(format_utc(*records.last_since), "2026-01-02T00:00:00.000Z");

  r = route(get("/api/v1/events"), publisher, nullptr, &records);
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.body["events"].size(), 3u);
  EXPECT_EQ(r.body["events"][2]["detail"], "plansd started");
  EXPECT_FALSE(r.body.contains("next_since"));
}

TEST(RecordRoutes, BadParametersNoStorageAndAFailingStorageAreJsonErrors) {
  bus::SnapshotPublisher publisher;
  MemoryRecords records;
  auto r = route(get("/api/v1/events", {{"limit", "0"}}), publisher, nullptr, &records);
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(error_of(r), "limit: '0' is not an integer in 1..10000");
  r = route(get("/api/v1/fixes", {{"kind", "gnss"}}), publisher, nullptr, &records);
  EXPECT_EQ(r.status, 400);
  r = route(get("/api/v1/fixes"), publisher, nullptr, nullptr);
  EXPECT_EQ(r.status, 503);
  EXPECT_EQ(error_of(r), "no storage configured: no fixes");
  records.fail = true;
  r = route(get("/api/v1/events"), publisher, nullptr, &records);
  EXPECT_EQ(r.status, 500);
  EXPECT_EQ(error_of(r), "events storage failed: disk I/O error");
  r = route({"POST", "/api/v1/events", {}}, publisher, nullptr, &records);
  EXPECT_EQ(r.status, 405);
}

}  // namespace
}  // namespace plans::api
