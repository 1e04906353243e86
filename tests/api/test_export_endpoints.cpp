// GET /api/v1/track.geojson and /api/v1/track.gpx without HTTP: /track's parameters (limit not
// among them), the media types and file names, 503 without storage, 500 a failing one, 413 past
// the bound.
#include "api/export_endpoints.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "tests/api/fixtures.hpp"

namespace plans::api {
namespace {

using test::MemoryTrack;
using test::sample_track;

ApiReply get(const std::vector<Endpoint>& endpoints, const std::string& path, ApiRequest::Params params = {}) {
  for (const auto& e : endpoints) {
    if (e.pattern == path) return Endpoints::dispatch(e, ApiRequest("GET", path, std::move(params)));
  }
  throw std::logic_error("no endpoint " + path);
}

TEST(ExportEndpoints, GeojsonAndGpxWithTheirMediaTypesAndFileNames) {
  const MemoryTrack track(sample_track(5), sample_track(2));
  const auto endpoints = track_export_endpoints(&track);
  ASSERT_EQ(endpoints.size(), 2u);
  const ApiReply geo = get(endpoints, "/api/v1/track.geojson");
  EXPECT_EQ(geo.status, 200);
  EXPECT_EQ(geo.content_type, "application/geo+json");
  EXPECT_EQ(geo.filename, "plans-track.geojson");
  ASSERT_TRUE(geo.raw);
  EXPECT_EQ(*geo.raw, track_geojson(sample_track(5), false));
  const ApiReply gpx = get(endpoints, "/api/v1/track.gpx", {{"smoothed", "true"}});
  EXPECT_EQ(gpx.status, 200);
  EXPECT_EQ(gpx.content_type, "application/gpx+xml");
  EXPECT_EQ(gpx.filename, "plans-track-smoothed.gpx");
  ASSERT_TRUE(gpx.raw);
  EXPECT_EQ(*gpx.raw, track_gpx(sample_track(2), true));
}

TEST(ExportEndpoints, SinceAndUntilBoundThePoints) {
  const MemoryTrack track(sample_track(10));
  const auto endpoints = track_export_endpoints(&track);
  const auto points = sample_track(10);
  const ApiReply r = get(endpoints, "/api/v1/track.geojson",
                         {{"since", "2026-01-02T03:04:07.678901Z"}, {"until", "2026-01-02T03:04:09.678901Z"}});
  ASSERT_EQ(r.status, 200) << r.body.dump();
  EXPECT_EQ(*r.raw, track_geojson({points.begin() + 2, points.begin() + 5}, false));
}

TEST(ExportEndpoints, TracksParametersValidatedLimitUnknown) {
  const MemoryTrack track(sample_track(3));
  const auto endpoints = track_export_endpoints(&track);
  for (const auto& path : {"/api/v1/track.geojson", "/api/v1/track.gpx"}) {
    ApiReply r = get(endpoints, path, {{"limit", "5"}});
    EXPECT_EQ(r.status, 400);
    EXPECT_EQ(r.body["error"], "unknown parameter 'limit' (expected since, until, or smoothed)");
    r = get(endpoints, path, {{"since", "yesterday"}});
    EXPECT_EQ(r.status, 400);
    EXPECT_NE(r.body["error"].get<std::string>().find("since: 'yesterday'"), std::string::npos);
    r = get(endpoints, path, {{"smoothed", "yes"}});
    EXPECT_EQ(r.status, 400);
    EXPECT_EQ(r.body["error"], "smoothed: 'yes' is not true or false");
    r = get(endpoints, path, {{"since", "2026-01-03"}, {"until", "2026-01-02"}});
    EXPECT_EQ(r.status, 400);
    EXPECT_FALSE(r.raw);
  }
}

TEST(ExportEndpoints, NoStorage503FailingStorage500TooMany413) {
  EXPECT_EQ(get(track_export_endpoints(nullptr), "/api/v1/track.gpx").status, 503);
  struct Failing : TrackSource {
    TrackPage query(std::optional<bus::UtcTime>, std::optional<bus::UtcTime>, int, bool) const override {
      throw std::runtime_error("database disk image is malformed");
    }
  } failing;
  const ApiReply bad = get(track_export_endpoints(&failing), "/api/v1/track.geojson");
  EXPECT_EQ(bad.status, 500);
  EXPECT_EQ(bad.body["error"], "track storage failed: database disk image is malformed");
  const MemoryTrack track(sample_track(11));
  const ApiReply big = get(track_export_endpoints(&track, 10), "/api/v1/track.gpx");
  EXPECT_EQ(big.status, 413);
  EXPECT_NE(big.body["error"].get<std::string>().find("narrow since/until"), std::string::npos);
}

TEST(ExportEndpoints, OnlyGet) {
  const MemoryTrack track(sample_track(1));
  const auto endpoints = track_export_endpoints(&track);
  const ApiReply r = Endpoints::dispatch(endpoints[1], ApiRequest("POST", "/api/v1/track.gpx"));
  EXPECT_EQ(r.status, 405);
  EXPECT_EQ(r.allow, "GET, HEAD");
}

}  // namespace
}  // namespace plans::api
