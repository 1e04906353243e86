// The track exports' formatting: GeoJSON (RFC 7946) and GPX 1.1 text from track points, and the
// reading of every page between since and until with its bound.
// GCC 12 warns falsely inside std::regex's std::function under -fsanitize (-Wmaybe-uninitialized in
// bits/std_function.h, GCC bug 105562), which -Werror would make an error in the sanitizer build.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "api/export.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <regex>
#include <stdexcept>

#include "api/endpoints.hpp"
#include "api/time.hpp"
#include "tests/api/fixtures.hpp"

namespace plans::api {
namespace {

using test::MemoryTrack;
using test::sample_time;
using test::sample_track;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(Fixed, AtMostTheDecimalsAskedForWithoutTrailingZeros) {
  EXPECT_EQ(fixed(25.123456789, 7), "25.1234568");
  EXPECT_EQ(fixed(100.0, 7), "100");
  EXPECT_EQ(fixed(-0.5, 3), "-0.5");
  EXPECT_EQ(fixed(-0.00000001, 7), "0");  // not "-0"
  EXPECT_EQ(fixed(179.99999999, 7), "180");
}

TEST(XmlEscape, EntitiesForTheFiveAndNoControlCharacters) {
  EXPECT_EQ(xml_escape("a&b<c>d\"e'f"), "a&amp;b&lt;c&gt;d&quot;e&apos;f");
  EXPECT_EQ(xml_escape(std::string("x\x01y\tz\n", 6)), "xy\tz\n");
  EXPECT_EQ(xml_escape("Hämeenlinna"), "Hämeenlinna");  // UTF-8 passes
}

TEST(TrackGeojson, ALineStringThenAPointPerPointLonLatHeight) {
  const auto points = sample_track(3);
  const Json j = Json::parse(track_geojson(points, false));
  EXPECT_EQ(j["type"], "FeatureCollection");
  ASSERT_EQ(j["features"].size(), 4u);
  const Json& line = j["features"][0];
  EXPECT_EQ(line["type"], "Feature");
  EXPECT_EQ(line["geometry"]["type"], "LineString");
  ASSERT_EQ(line["geometry"]["coordinates"].size(), 3u);
  EXPECT_EQ(line["geometry"]["coordinates"][1], Json::parse("[25.0002, 65.0001, 101]"));
  EXPECT_EQ(line["properties"]["name"], "PLANS track");
  EXPECT_EQ(line["properties"]["count"], 3);
  EXPECT_EQ(line["properties"]["start"], "2026-01-02T03:04:05.678Z");
  EXPECT_EQ(line["properties"]["end"], "2026-01-02T03:04:07.678Z");
  for (int i = 0; i < 3; ++i) {
    const Json& f = j["features"][static_cast<std::size_t>(i + 1)];
    EXPECT_EQ(f["geometry"]["type"], "Point");
    EXPECT_DOUBLE_EQ(f["geometry"]["coordinates"][0].get<double>(), points[static_cast<std::size_t>(i)].lon_deg);
    EXPECT_DOUBLE_EQ(f["geometry"]["coordinates"][1].get<double>(), points[static_cast<std::size_t>(i)].lat_deg);
    EXPECT_EQ(f["properties"]["time"], format_utc(points[static_cast<std::size_t>(i)].time));
    EXPECT_EQ(f["properties"]["sigma_north_m"], 10.0 + i);
    EXPECT_EQ(f["properties"]["sigma_east_m"], 20.0 + i);
    EXPECT_EQ(f["properties"]["speed_mps"], 0.5 * i);
  }
}

TEST(TrackGeojson, SevenDecimalsAtMost) {
  auto points = sample_track(2);
  points[0].lat_deg = 65.123456789012;
  points[0].lon_deg = -25.987654321098;
  points[0].height_m = 12.3456789;
  const std::string text = track_geojson(points, true);
  EXPECT_NE(text.find("[-25.9876543,65.1234568,12.346]"), std::string::npos) << text;
  const std::regex long_decimals("[0-9]\\.[0-9]{8,}");
  EXPECT_FALSE(std::regex_search(text, long_decimals)) << text;
  EXPECT_EQ(Json::parse(text)["features"][0]["properties"]["name"], "PLANS smoothed track");
}

TEST(TrackGeojson, UnknownNumbersAreNullAPointWithoutPositionIsLeftOut) {
  auto points = sample_track(3);
  points[0].height_m = kNaN;
  points[0].sigma_east_m = kNaN;
  points[1].lat_deg = kNaN;
  const Json j = Json::parse(track_geojson(points, false));
  ASSERT_EQ(j["features"].size(), 3u);  // the line of two, two points
  EXPECT_EQ(j["features"][0]["geometry"]["coordinates"][0].size(), 2u);  // [lon, lat]
  EXPECT_TRUE(j["features"][1]["properties"]["sigma_east_m"].is_null());
  EXPECT_EQ(j["features"][2]["properties"]["time"], format_utc(points[2].time));
}

TEST(TrackGeojson, NoLineStringBelowTwoPoints) {
  EXPECT_EQ(Json::parse(track_geojson({}, false))["features"].size(), 0u);
  const Json one = Json::parse(track_geojson(sample_track(1), false));
  ASSERT_EQ(one["features"].size(), 1u);
  EXPECT_EQ(one["features"][0]["geometry"]["type"], "Point");
}

TEST(TrackGpx, TrkSegTrkptWithEleAndTimeInTheSchemasOrder) {
  const auto points = sample_track(2);
  const std::string gpx = track_gpx(points, false);
  EXPECT_EQ(gpx.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<gpx version=\"1.1\" creator=\"plansd\" "
                      "xmlns=\"http://www.topografix.com/GPX/1/1\"", 0), 0u) << gpx;
  EXPECT_NE(gpx.find("<trkpt lat=\"65.0001\" lon=\"25.0002\"><ele>101</ele><time>2026-01-02T03:04:06.678Z</time></trkpt>"),
            std::string::npos) << gpx;
  // metadata (name, bounds) before trk; in trk the name before trkseg.
  const auto at = [&](const char* s) { return gpx.find(s); };
  EXPECT_LT(at("<metadata>"), at("<bounds minlat=\"65\" minlon=\"25\" maxlat=\"65.0001\" maxlon=\"25.0002\"/>"));
  EXPECT_LT(at("</metadata>"), at("<trk>"));
  EXPECT_LT(at("<trk>\n  <name>PLANS track</name>"), at("<trkseg>"));
  EXPECT_NE(at("</trkseg>\n </trk>\n</gpx>\n"), std::string::npos);
}

TEST(TrackGpx, NoEleWithoutAHeightNoPointWithoutAPositionNoBoundsWhenEmpty) {
  auto points = sample_track(3);
  points[0].height_m = kNaN;
  points[2].lon_deg = kNaN;
  const std::string gpx = track_gpx(points, true);
  EXPECT_NE(gpx.find("<trkpt lat=\"65\" lon=\"25\"><time>"), std::string::npos) << gpx;
  EXPECT_EQ(gpx.find("lat=\"65.0002\""), std::string::npos) << gpx;
  EXPECT_NE(gpx.find("<name>PLANS smoothed track</name>"), std::string::npos);
  const std::string empty = track_gpx({}, false);
  EXPECT_EQ(empty.find("<bounds"), std::string::npos);
  EXPECT_NE(empty.find("<trkseg>\n  </trkseg>"), std::string::npos) << empty;
}

TEST(ReadWholeTrack, EveryPageBetweenSinceAndUntil) {
  const MemoryTrack track(sample_track(25000), sample_track(3));  // three pages of 10000
  TrackQuery q;
  auto all = read_whole_track(track, q);
  ASSERT_EQ(all.size(), 25000u);
  for (std::size_t i = 1; i < all.size(); ++i) ASSERT_LT(all[i - 1].time, all[i].time) << i;
  q.since = sample_time() + std::chrono::seconds(5);
  q.until = sample_time() + std::chrono::seconds(10004);  // the second page would start at 10005
  all = read_whole_track(track, q);
  ASSERT_EQ(all.size(), 10000u);
  EXPECT_EQ(all.front().time, *q.since);
  EXPECT_EQ(all.back().time, *q.until);
  q = {};
  q.smoothed = true;
  EXPECT_EQ(read_whole_track(track, q).size(), 3u);
}

TEST(ReadWholeTrack, PastTheBoundA413ThatSaysWhereToNarrow) {
  const MemoryTrack track(sample_track(30));
  EXPECT_EQ(read_whole_track(track, {}, 30).size(), 30u);
  try {
    read_whole_track(track, {}, 29);
    FAIL() << "no 413";
  } catch (const ApiError& e) {
    EXPECT_EQ(e.status, 413);
    const std::string m = e.what();
    EXPECT_NE(m.find("more than 29 points"), std::string::npos) << m;
    EXPECT_NE(m.find("until=" + format_utc(sample_time() + std::chrono::seconds(28), 6)), std::string::npos) << m;
    EXPECT_NE(m.find("since=" + format_utc(sample_time() + std::chrono::seconds(29), 6)), std::string::npos) << m;
  }
}

TEST(ReadWholeTrack, TheSourcesFailureGoesThrough) {
  struct Failing : TrackSource {
    TrackPage query(std::optional<bus::UtcTime>, std::optional<bus::UtcTime>, int, bool) const override {
      throw std::runtime_error("disk I/O error");
    }
  } failing;
  EXPECT_THROW(read_whole_track(failing, {}), std::runtime_error);
}

}  // namespace
}  // namespace plans::api
