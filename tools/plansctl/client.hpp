// The HTTP client side of plansctl: GET a document from a running plansd's API (docs/interfaces.md,
// "HTTP/JSON API"). cpp-httplib stays in client.cpp.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace plans::plansctl {

inline constexpr const char* kDefaultApiUrl = "http://127.0.0.1:8947";

// "http://host[:port][/prefix]" or "https://…"; the prefix is for an API behind a reverse proxy
// (http://gateway/plans → http://gateway/plans/api/v1/position). IPv6 hosts in brackets.
struct ApiUrl {
  std::string scheme;  // "http" or "https"
  std::string host;    // without brackets
  int port = 0;        // 1..65535 (default 80 / 443)
  std::string prefix;  // "" or "/plans" (no trailing '/')
  std::string text;    // as the user wrote it, for messages
};

// Throws UsageError naming --url and what was expected.
ApiUrl parse_api_url(const std::string& text);

class ApiClient {
 public:
  explicit ApiClient(ApiUrl url) : url_(std::move(url)) {}

  // GET prefix + path (e.g. "/api/v1/position") with the query `params` (escaped here), and the
  // JSON document of a 200 answer, keys in the server's order. Throws std::runtime_error with a
  // message naming the URL when the server cannot be reached (is plansd running?), when it
  // answers with an HTTP error (the message carries the server's {"error"} text), or when the
  // answer is not JSON.
  using Params = std::vector<std::pair<std::string, std::string>>;
  nlohmann::ordered_json get(const std::string& path, const Params& params = {}) const;

 private:
  ApiUrl url_;
};

}  // namespace plans::plansctl
