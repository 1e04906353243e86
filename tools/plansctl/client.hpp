// The HTTP client side of plansctl: GET a document from a running plansd's API (docs/interfaces.md,
// "HTTP/JSON API"). cpp-httplib stays in client.cpp.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace plans::plansctl {

inline constexpr const char* kDefaultApiUrl = "http://127.0.0.1:8947";
inline constexpr const char* kDefaultTokenFile = "/etc/plans/api-token";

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
  // The same for a document that is not JSON (GPX, GeoJSON): the body of a 200 answer as it came.
  std::string get_text(const std::string& path, const Params& params = {}) const;

  // A write: `method` ("POST", "PUT", "DELETE") with `body` as JSON (none for DELETE) and the
  // bearer token; the JSON of a 2xx answer. Errors as get(), the server's {"error"} text in them
  // (401 or 403: the message also names the token file). send_raw sends `body` as is with its
  // content type (a GPX import).
  nlohmann::ordered_json send(const std::string& method, const std::string& path,
                              const nlohmann::ordered_json* body) const;
  nlohmann::ordered_json send_raw(const std::string& method, const std::string& path, const std::string& body,
                                  const std::string& content_type) const;
  // The bearer token for writes (and for reads from an API off loopback).
  void set_token(std::string token, std::string from) {
    token_ = std::move(token);
    token_from_ = std::move(from);
  }

 private:
  struct Answer {
    int status = 0;
    std::string body;
  };
  Answer exchange(const std::string& method, const std::string& path, const Params& params, const std::string* body,
                  const std::string& content_type) const;
  nlohmann::ordered_json json_of(const std::string& method, const std::string& path, const Answer& a) const;
  ApiUrl url_;
  std::string token_, token_from_;
};

// The token for writes: the first line of --token-file FILE (default /etc/plans/api-token).
// Throws std::runtime_error naming the file and the option when it cannot be read.
std::string read_token(const std::string& file);

}  // namespace plans::plansctl
