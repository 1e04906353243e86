// Who may write (api/auth.hpp): the token file, the constant-time comparison, which hosts are
// loopback, and authorize()'s 401/403 for writes and, off loopback, reads.
#include "api/auth.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace plans::api {
namespace {

namespace fs = std::filesystem;
const std::string kToken = "0123456789abcdef0123456789abcdef";

class TokenFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("plans-auth-" + std::to_string(::getpid()));
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path write(const std::string& text) {
    const fs::path p = dir / "api-token";
    std::ofstream(p) << text;
    return p;
  }
  // The message read_token_file throws for `file`, "" if it does not throw.
  static std::string error_of(const fs::path& file) {
    try {
      read_token_file(file);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir;
};

TEST_F(TokenFile, TheFirstLineTrimmed) {
  EXPECT_EQ(read_token_file(write("  " + kToken + " \r\nsecond line\n")), kToken);
  EXPECT_EQ(read_token_file(write(kToken)), kToken);  // no newline at the end
}

TEST_F(TokenFile, MissingEmptyOrShortNamesTheFile) {
  const fs::path missing = dir / "none";
  EXPECT_EQ(error_of(missing), "cannot read the API token file " + missing.string());
  const fs::path empty = write("\n" + kToken + "\n");
  EXPECT_EQ(error_of(empty), "the API token file " + empty.string() + " has an empty first line");
  const std::string short_one = error_of(write("abc123\n"));
  EXPECT_NE(short_one.find("is 6 characters long; it needs at least 16"), std::string::npos) << short_one;
  EXPECT_NE(short_one.find((dir / "api-token").string()), std::string::npos) << short_one;
  EXPECT_EQ(error_of(write("0123456789abcdef")), "");  // 16 is enough
}

TEST(ConstantTimeEqual, EqualOnlyForTheSameBytes) {
  EXPECT_TRUE(constant_time_equal("", ""));
  EXPECT_TRUE(constant_time_equal(kToken, kToken));
  EXPECT_FALSE(constant_time_equal(kToken, kToken + "0"));  // a longer one with the same prefix
  EXPECT_FALSE(constant_time_equal(kToken + "0", kToken));
  EXPECT_FALSE(constant_time_equal(kToken, ""));
  std::string last = kToken;
  last.back() = 'X';
  EXPECT_FALSE(constant_time_equal(kToken, last));
  std::string first = kToken;
  first.front() = 'X';
  EXPECT_FALSE(constant_time_equal(kToken, first));
  EXPECT_FALSE(constant_time_equal(std::string("a\0b", 3), std::string("a\0c", 3)));
}

TEST(IsLoopbackHost, OnlyAddressesOfThisMachineAlone) {
  for (const char* h : {"127.0.0.1", "127.1.2.3", "127.255.255.255", "::1", "localhost", "::ffff:127.0.0.1"}) {
    EXPECT_TRUE(is_loopback_host(h)) << h;
  }
  for (const char* h : {"0.0.0.0", "::", "192.168.1.10", "128.0.0.1", "10.0.0.1", "::ffff:10.0.0.1", "fe80::1",
                        "example.org", "", "127.0.0.1.example.org"}) {
    EXPECT_FALSE(is_loopback_host(h)) << h;
  }
}

AuthConfig with_token(bool reads_need_token = false) {
  AuthConfig a;
  a.token = kToken;
  a.reads_need_token = reads_need_token;
  return a;
}

TEST(Authorize, ReadsAreOpenOnLoopback) {
  for (const char* m : {"GET", "HEAD"}) {
    EXPECT_FALSE(authorize(with_token(), m, ""));
    EXPECT_FALSE(authorize(AuthConfig{}, m, ""));  // even without a token configured
  }
}

TEST(Authorize, AWriteWithoutABearerHeaderIs401) {
  for (const char* m : {"POST", "PUT", "DELETE", "PATCH"}) {
    for (const char* h : {"", "Basic dXNlcjpwYXNz", "Bearer", "Token " "0123456789abcdef0123456789abcdef"}) {
      const auto r = authorize(with_token(), m, h);
      ASSERT_TRUE(r) << m << " " << h;
      EXPECT_EQ(r->status, 401) << m << " " << h;
      EXPECT_NE(r->message.find("Authorization: Bearer <token>"), std::string::npos) << r->message;
      EXPECT_NE(r->message.find("token_file"), std::string::npos) << r->message;
    }
  }
}

TEST(Authorize, AWrongTokenIs403TheRightOnePasses) {
  auto r = authorize(with_token(), "POST", "Bearer 0123456789abcdef0123456789abcdeX");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_EQ(r->message, "the bearer token is not this plansd's API token");
  r = authorize(with_token(), "POST", "Bearer " + kToken.substr(1));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_FALSE(authorize(with_token(), "POST", "Bearer " + kToken));
  EXPECT_FALSE(authorize(with_token(), "DELETE", "bearer  " + kToken + " "));  // scheme in any case, blanks
}

TEST(Authorize, NoTokenConfiguredRefusesEveryWriteWith403) {
  const auto r = authorize(AuthConfig{}, "PUT", "Bearer " + kToken);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  EXPECT_NE(r->message.find("no API token"), std::string::npos) << r->message;
  EXPECT_NE(r->message.find("[api] token_file"), std::string::npos) << r->message;
}

TEST(Authorize, OffLoopbackReadsNeedTheTokenToo) {
  const AuthConfig a = with_token(true);
  for (const char* m : {"GET", "HEAD"}) {
    auto r = authorize(a, m, "");
    ASSERT_TRUE(r) << m;
    EXPECT_EQ(r->status, 401);
    EXPECT_NE(r->message.find("reads on this address"), std::string::npos) << r->message;
    r = authorize(a, m, "Bearer wrong-token-wrong-token");
    ASSERT_TRUE(r) << m;
    EXPECT_EQ(r->status, 403);
    EXPECT_FALSE(authorize(a, m, "Bearer " + kToken)) << m;
  }
}

}  // namespace
}  // namespace plans::api
