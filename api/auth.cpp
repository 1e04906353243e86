#include "api/auth.hpp"

#include <arpa/inet.h>

#include <cctype>
#include <fstream>
#include <stdexcept>

namespace plans::api {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

constexpr std::size_t kMinTokenLength = 16;

}  // namespace

std::string read_token_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read the API token file " + file.string());
  std::string line;
  std::getline(in, line);
  const std::string token(trim(line));
  if (token.empty()) throw std::runtime_error("the API token file " + file.string() + " has an empty first line");
  if (token.size() < kMinTokenLength) {
    throw std::runtime_error("the token in " + file.string() + " is " + std::to_string(token.size()) +
                             " characters long; it needs at least " + std::to_string(kMinTokenLength) +
                             " (e.g. `openssl rand -hex 32`)");
  }
  return token;
}

bool constant_time_equal(std::string_view a, std::string_view b) {
  // Every byte of the longer one is looked at whatever the contents; only the lengths leak.
  const std::size_t n = a.size() > b.size() ? a.size() : b.size();
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff = static_cast<unsigned char>(diff | (x ^ y));
  }
  // Through a volatile, so the compiler cannot stop at the first difference.
  volatile unsigned char result = diff;
  return result == 0;
}

bool is_loopback_host(std::string_view host) {
  if (host == "localhost") return true;
  const std::string h(host);
  in_addr v4{};
  if (::inet_pton(AF_INET, h.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (::inet_pton(AF_INET6, h.c_str(), &v6) == 1) {
    if (IN6_IS_ADDR_LOOPBACK(&v6)) return true;
    if (IN6_IS_ADDR_V4MAPPED(&v6)) return v6.s6_addr[12] == 127;
  }
  return false;
}

std::optional<Refusal> authorize(const AuthConfig& auth, std::string_view method,
                                 std::string_view authorization_header) {
  const bool write = method != "GET" && method != "HEAD";
  if (!write && !auth.reads_need_token) return std::nullopt;
  const std::string_view what = write ? "writes" : "reads on this address";
  std::string_view h = trim(authorization_header);
  constexpr std::string_view kBearer = "Bearer ";
  bool bearer = h.size() >= kBearer.size();
  for (std::size_t i = 0; bearer && i < kBearer.size(); ++i) {  // the scheme is case-insensitive
    bearer = std::tolower(static_cast<unsigned char>(h[i])) == std::tolower(static_cast<unsigned char>(kBearer[i]));
  }
  if (!bearer) {
    return Refusal{401, std::string(what) + " need an Authorization: Bearer <token> header (the token is the first line of "
                        "[api] token_file, /etc/plans/api-token by default; plansctl --token-file)"};
  }
  const std::string_view given = trim(h.substr(kBearer.size()));
  if (!auth.token) {
    return Refusal{403, "this plansd has no API token ([api] token_file missing or unreadable at start): writes are refused"};
  }
  if (!constant_time_equal(given, *auth.token)) return Refusal{403, "the bearer token is not this plansd's API token"};
  return std::nullopt;
}

}  // namespace plans::api
