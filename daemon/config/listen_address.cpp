// The API's listen address: "HOST:PORT" or "[IPv6]:PORT", as cpp-httplib, curl and systemd's
// ListenStream= write it.
#include <arpa/inet.h>
#include <netinet/in.h>

#include <stdexcept>
#include <string>

#include "daemon/config/config.hpp"

namespace plans::config {

namespace {

bool ipv4(const std::string& host) {
  in_addr a{};
  return inet_pton(AF_INET, host.c_str(), &a) == 1;
}

bool ipv6(const std::string& host) {
  in6_addr a{};
  return inet_pton(AF_INET6, host.c_str(), &a) == 1;
}

bool alnum(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
}

// RFC 1123 host name: dot-separated labels of 1–63 letters, digits and inner hyphens, ≤ 253 in all.
bool host_name(std::string_view host) {
  if (host.empty() || host.size() > 253) return false;
  std::size_t begin = 0;
  while (begin <= host.size()) {
    std::size_t end = host.find('.', begin);
    if (end == std::string_view::npos) end = host.size();
    const std::string_view label = host.substr(begin, end - begin);
    if (label.empty() || label.size() > 63 || label.front() == '-' || label.back() == '-')
      return false;
    for (const char c : label) {
      if (!alnum(c) && c != '-') return false;
    }
    begin = end + 1;
  }
  return true;
}

bool numeric(std::string_view host) {
  for (const char c : host) {
    if (!(c >= '0' && c <= '9') && c != '.') return false;
  }
  return true;
}

std::uint16_t parse_port(std::string_view text) {
  const std::string quoted = "port '" + std::string(text) + "'";
  if (text.empty()) throw std::invalid_argument("no port after ':'");
  if (text.size() > 5) throw std::invalid_argument(quoted + " is not in [1, 65535]");
  long value = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') throw std::invalid_argument(quoted + " is not a number");
    value = value * 10 + (c - '0');
  }
  if (value < 1 || value > 65535) throw std::invalid_argument(quoted + " is not in [1, 65535]");
  return static_cast<std::uint16_t>(value);
}

}  // namespace

ListenAddress parse_listen_address(std::string_view text) {
  ListenAddress address;
  std::string_view port;
  if (!text.empty() && text.front() == '[') {
    const std::size_t close = text.find(']');
    if (close == std::string_view::npos)
      throw std::invalid_argument("no ']' after the IPv6 address");
    address.host = std::string(text.substr(1, close - 1));
    if (!ipv6(address.host)) {
      throw std::invalid_argument("'" + address.host + "' is not an IPv6 address");
    }
    if (close + 1 >= text.size() || text[close + 1] != ':') {
      throw std::invalid_argument("no ':PORT' after the IPv6 address");
    }
    port = text.substr(close + 2);
  } else {
    const std::size_t colon = text.rfind(':');
    if (colon == std::string_view::npos) throw std::invalid_argument("no ':PORT'");
    address.host = std::string(text.substr(0, colon));
    if (address.host.find(':') != std::string::npos) {
      throw std::invalid_argument("an IPv6 address needs brackets, as in [::1]:8947");
    }
    if (address.host.empty()) throw std::invalid_argument("no host before ':'");
    if (numeric(address.host)) {
      if (!ipv4(address.host)) {
        throw std::invalid_argument("'" + address.host + "' is not an IPv4 address");
      }
    } else if (!host_name(address.host)) {
      throw std::invalid_argument("'" + address.host + "' is not a host name");
    }
    port = text.substr(colon + 1);
  }
  address.port = parse_port(port);
  return address;
}

std::string format_listen_address(const ListenAddress& address) {
  const std::string port = std::to_string(address.port);
  if (address.host.find(':') != std::string::npos) return "[" + address.host + "]:" + port;
  return address.host + ":" + port;
}

}  // namespace plans::config
