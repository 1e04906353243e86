// outputs/gpsd_server: the conversation gpsd's clients have with gpsd, over a socket: VERSION on
// connect, ?WATCH answered with DEVICES and WATCH, then TPV and ATT each epoch; ?POLL, ?DEVICES,
// ?VERSION; an unknown request is an ERROR; "nmea":true streams the NMEA sentences.
#include <gtest/gtest.h>

#include "outputs/gpsd_server.hpp"
#include "tests/outputs/client.hpp"
#include "tests/outputs/snapshot_fixture.hpp"

namespace plans::outputs {
namespace {

using namespace std::chrono_literals;
using gpsd::Json;

Json object(const std::optional<std::string>& line) {
  EXPECT_TRUE(line);
  if (!line) return Json();
  EXPECT_EQ(line->substr(line->size() - 3), "}\r\n") << *line;
  return Json::parse(*line);
}

struct Fixture {
  bus::SnapshotPublisher publisher;
  GpsdServer server{ListenConfig{"127.0.0.1", 0, 8}, publisher, "0.1.0", "plansd 0.1.0"};
  Fixture() {
    publisher.publish(std::make_shared<bus::Snapshot>(test::navigating(69.65, 18.95, 45)));
    server.start();
  }
};

TEST(GpsdServer, VersionThenWatchThenTpvAndAtt) {
  Fixture f;
  test::Client c(f.server.port());
  const Json v = object(c.line());
  EXPECT_EQ(v["class"], "VERSION");
  EXPECT_EQ(v["proto_major"], 3);
  ASSERT_TRUE(c.send("?WATCH={\"enable\":true,\"json\":true};"));
  EXPECT_EQ(object(c.line())["class"], "DEVICES");
  const Json w = object(c.line());
  EXPECT_EQ(w["class"], "WATCH");
  EXPECT_EQ(w["enable"], true);
  EXPECT_EQ(w["json"], true);
  // The snapshot stands still: one epoch a wall second.
  const Json t = object(c.line(3s));
  EXPECT_EQ(t["class"], "TPV");
  EXPECT_DOUBLE_EQ(t["lat"].get<double>(), 69.65);
  EXPECT_EQ(t["status"], 6);
  const Json a = object(c.line());
  EXPECT_EQ(a["class"], "ATT");
  EXPECT_NEAR(a["heading"].get<double>(), 45, 1e-9);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(object(c.line(3s))["class"], "TPV");
  EXPECT_GT(std::chrono::steady_clock::now() - t0, 700ms) << "one a second, not faster";
  EXPECT_GE(f.server.health().messages_sent, 7u);
}

TEST(GpsdServer, NotWatchingGetsNothingButAnswers) {
  Fixture f;
  test::Client c(f.server.port());
  object(c.line());
  EXPECT_FALSE(c.line(1500ms)) << "no reports before ?WATCH";
  ASSERT_TRUE(c.send("?POLL;\n"));
  const Json p = object(c.line());
  EXPECT_EQ(p["class"], "POLL");
  EXPECT_EQ(p["tpv"][0]["class"], "TPV");
  ASSERT_TRUE(c.send("?DEVICES;?VERSION;\n"));
  EXPECT_EQ(object(c.line())["class"], "DEVICES");
  EXPECT_EQ(object(c.line())["class"], "VERSION");
  ASSERT_TRUE(c.send("?FROB;\n"));
  const Json e = object(c.line());
  EXPECT_EQ(e["class"], "ERROR");
  EXPECT_NE(e["message"].get<std::string>().find("FROB"), std::string::npos);
}

TEST(GpsdServer, NmeaWatchStreamsSentences) {
  Fixture f;
  test::Client c(f.server.port());
  object(c.line());
  ASSERT_TRUE(c.send("?WATCH={\"enable\":true,\"nmea\":true};"));
  EXPECT_EQ(object(c.line())["class"], "DEVICES");
  EXPECT_EQ(object(c.line())["nmea"], true);
  const auto first = c.line(3s);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->substr(0, 6), "$INGGA");
  EXPECT_EQ(first->substr(first->size() - 2), "\r\n");
}

TEST(GpsdServer, WatchOffStopsTheReports) {
  Fixture f;
  test::Client c(f.server.port());
  object(c.line());
  ASSERT_TRUE(c.send("?WATCH={\"enable\":true};"));
  object(c.line());
  object(c.line());
  ASSERT_TRUE(c.send("?WATCH={\"enable\":false};"));
  // Reports already queued may come first; then the WATCH, then silence.
  for (;;) {
    const Json j = object(c.line(3s));
    if (j.is_null() || j["class"] == "WATCH") break;
  }
  EXPECT_FALSE(c.line(1500ms));
}

}  // namespace
}  // namespace plans::outputs
