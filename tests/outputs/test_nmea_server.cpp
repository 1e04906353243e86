// outputs/nmea_server: every client gets the sentences each epoch; what a client sends is ignored.
#include <gtest/gtest.h>

#include "bridges/nmea/parser.hpp"
#include "outputs/nmea_server.hpp"
#include "tests/outputs/client.hpp"
#include "tests/outputs/snapshot_fixture.hpp"

namespace plans::outputs {
namespace {

using namespace std::chrono_literals;

TEST(NmeaServer, SendsTheSentencesToEveryClient) {
  bus::SnapshotPublisher publisher;
  publisher.publish(std::make_shared<bus::Snapshot>(test::navigating(-45.5, -170.25)));
  NmeaServer server(ListenConfig{"127.0.0.1", 0, 4}, publisher);
  server.start();
  test::Client a(server.port()), b(server.port());
  ASSERT_TRUE(b.send("$GPGGA,ignored*00\r\n\x01\x02 junk\n"));
  for (test::Client* c : {&a, &b}) {
    std::vector<std::string> types;
    for (int i = 0; i < 6; ++i) {
      const auto l = c->line(3s);
      ASSERT_TRUE(l);
      EXPECT_EQ(l->substr(l->size() - 2), "\r\n");
      const auto r = nmea::parse(l->substr(0, l->size() - 2));
      EXPECT_TRUE(r.ok() || (r.address == "INHDT" && r.status == nmea::Status::unsupported)) << *l << r.message;
      types.push_back(r.address);
    }
    EXPECT_EQ(types, (std::vector<std::string>{"INGGA", "INRMC", "INHDT", "INVTG", "INGST", "INZDA"}));
  }
  EXPECT_EQ(server.health().clients, 2u);
  EXPECT_GE(server.health().messages_sent, 12u);
}

}  // namespace
}  // namespace plans::outputs
