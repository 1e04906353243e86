// The API's listen address (daemon/config/listen_address.cpp).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "daemon/config/config.hpp"

namespace plans::config {
namespace {

using ::testing::HasSubstr;

std::string problem(std::string_view text) {
  try {
    parse_listen_address(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << text;
  return "";
}

TEST(ListenAddress, ParsesIpv4Ipv6AndHostNames) {
  EXPECT_EQ(parse_listen_address("127.0.0.1:8947"), (ListenAddress{"127.0.0.1", 8947}));
  EXPECT_EQ(parse_listen_address("0.0.0.0:1"), (ListenAddress{"0.0.0.0", 1}));
  EXPECT_EQ(parse_listen_address("[::1]:8947"), (ListenAddress{"::1", 8947}));
  EXPECT_EQ(parse_listen_address("[::]:65535"), (ListenAddress{"::", 65535}));
  EXPECT_EQ(parse_listen_address("[2001:db8::7]:80"), (ListenAddress{"2001:db8::7", 80}));
  EXPECT_EQ(parse_listen_address("localhost:8080"), (ListenAddress{"localhost", 8080}));
  EXPECT_EQ(parse_listen_address("nav-1.example.org:443"),
            (ListenAddress{"nav-1.example.org", 443}));
}

TEST(ListenAddress, FormatIsTheInverse) {
  for (const char* text : {"127.0.0.1:8947", "[::1]:8947", "[fe80::1]:1", "localhost:2"}) {
    EXPECT_EQ(format_listen_address(parse_listen_address(text)), text);
  }
}

TEST(ListenAddress, SaysWhatIsWrong) {
  EXPECT_THAT(problem("127.0.0.1"), HasSubstr("no ':PORT'"));
  EXPECT_THAT(problem("127.0.0.1:"), HasSubstr("no port"));
  EXPECT_THAT(problem(":8947"), HasSubstr("no host"));
  EXPECT_THAT(problem("127.0.0.1:0"), HasSubstr("port '0' is not in [1, 65535]"));
  EXPECT_THAT(problem("127.0.0.1:65536"), HasSubstr("not in [1, 65535]"));
  EXPECT_THAT(problem("127.0.0.1:123456"), HasSubstr("not in [1, 65535]"));
  EXPECT_THAT(problem("127.0.0.1:80a"), HasSubstr("not a number"));
  EXPECT_THAT(problem("::1:8947"), HasSubstr("IPv6 address needs brackets"));
  EXPECT_THAT(problem("[::1]8947"), HasSubstr("no ':PORT' after the IPv6 address"));
  EXPECT_THAT(problem("[::1:8947"), HasSubstr("no ']'"));
  EXPECT_THAT(problem("[127.0.0.1]:80"), HasSubstr("not an IPv6 address"));
  EXPECT_THAT(problem("300.1.2.3:80"), HasSubstr("'300.1.2.3' is not an IPv4 address"));
  EXPECT_THAT(problem("bad_host:80"), HasSubstr("not a host name"));
  EXPECT_THAT(problem("-lead.example:80"), HasSubstr("not a host name"));
  EXPECT_THAT(problem("a..b:80"), HasSubstr("not a host name"));
  EXPECT_THAT(problem(""), HasSubstr("no ':PORT'"));
}

}  // namespace
}  // namespace plans::config
