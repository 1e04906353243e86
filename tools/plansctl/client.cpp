#include "tools/plansctl/client.hpp"

#include <httplib.h>

#include <charconv>
#include <fstream>
#include <stdexcept>

#include "tools/cli/args.hpp"

namespace plans::plansctl {

using cli::UsageError;

namespace {

constexpr int kConnectTimeout_s = 5;
constexpr int kReadTimeout_s = 10;

[[noreturn]] void bad_url(const std::string& text, const std::string& why) {
  throw UsageError("--url: '" + text + "' " + why +
                   " (expected http://HOST[:PORT][/PREFIX], e.g. " + kDefaultApiUrl + ")");
}

// cpp-httplib 0.11 names its errors tersely ("Connection"); say what happened.
std::string describe(httplib::Error e) {
  switch (e) {
    case httplib::Error::Connection: return "connection refused or host unreachable";
    case httplib::Error::ConnectionTimeout: return "timed out connecting";
    case httplib::Error::Read: return "no complete answer (connection closed or read timed out)";
    case httplib::Error::Write: return "could not send the request";
    case httplib::Error::SSLConnection: return "TLS handshake failed";
    case httplib::Error::SSLServerVerification: return "the server's TLS certificate is untrusted";
    default: return httplib::to_string(e);
  }
}

}  // namespace

ApiUrl parse_api_url(const std::string& text) {
  ApiUrl url;
  url.text = text;
  const auto sep = text.find("://");
  if (sep == std::string::npos) bad_url(text, "has no scheme");
  url.scheme = text.substr(0, sep);
  if (url.scheme != "http" && url.scheme != "https") bad_url(text, "is not http or https");
  std::string rest = text.substr(sep + 3);
  const auto slash = rest.find('/');
  std::string authority = rest.substr(0, slash);
  if (slash != std::string::npos) {
    url.prefix = rest.substr(slash);
    if (url.prefix.find_first_of("?#") != std::string::npos) {
      bad_url(text, "has a query or fragment");
    }
    while (!url.prefix.empty() && url.prefix.back() == '/') url.prefix.pop_back();
  }
  if (authority.find('@') != std::string::npos) bad_url(text, "has user information");
  std::string port_text;
  if (!authority.empty() && authority.front() == '[') {
    const auto close = authority.find(']');
    if (close == std::string::npos) bad_url(text, "has an unclosed '['");
    url.host = authority.substr(1, close - 1);
    const std::string after = authority.substr(close + 1);
    if (!after.empty()) {
      if (after.front() != ':') bad_url(text, "has junk after the IPv6 address");
      port_text = after.substr(1);
      if (port_text.empty()) bad_url(text, "has an empty port");
    }
  } else {
    const auto colon = authority.rfind(':');
    url.host = authority.substr(0, colon);
    if (colon != std::string::npos) {
      port_text = authority.substr(colon + 1);
      if (port_text.empty()) bad_url(text, "has an empty port");
    }
  }
  if (url.host.empty()) bad_url(text, "has no host");
  url.port = url.scheme == "https" ? 443 : 80;
  if (!port_text.empty()) {
    int port = 0;
    const char* end = port_text.data() + port_text.size();
    const auto [ptr, ec] = std::from_chars(port_text.data(), end, port);
    if (ec != std::errc{} || ptr != end || port < 1 || port > 65535) {
      bad_url(text, "has port '" + port_text + "', not 1..65535");
    }
    url.port = port;
  }
  return url;
}

ApiClient::Answer ApiClient::exchange(const std::string& method, const std::string& path, const Params& params,
                                     const std::string* body, const std::string& content_type) const {
  const bool v6 = url_.host.find(':') != std::string::npos;
  const std::string origin = url_.scheme + "://" + (v6 ? "[" + url_.host + "]" : url_.host) + ":" +
                             std::to_string(url_.port);
  httplib::Client client(origin);
  client.set_connection_timeout(kConnectTimeout_s);
  client.set_read_timeout(kReadTimeout_s);
  std::string target = url_.prefix + path;
  if (!params.empty()) {
    httplib::Params query;
    for (const auto& [k, v] : params) query.emplace(k, v);
    target = httplib::append_query_params(target, query);
  }
  httplib::Headers headers{{"Accept", "application/json"}};
  if (!token_.empty()) headers.emplace("Authorization", "Bearer " + token_);
  httplib::Result res = method == "GET"      ? client.Get(target, headers)
                        : method == "DELETE" ? client.Delete(target, headers)
                        : method == "PUT"    ? client.Put(target, headers, body ? *body : std::string(), content_type)
                                             : client.Post(target, headers, body ? *body : std::string(), content_type);
  if (!res) {
    throw std::runtime_error("cannot reach the PLANS API at " + url_.text + ": " +
                             describe(res.error()) + " (is plansd running? see --url)");
  }
  return {res->status, res->body};
}

nlohmann::ordered_json ApiClient::json_of(const std::string& method, const std::string& path, const Answer& a) const {
  const std::string where = url_.text + " (" + method + " " + url_.prefix + path + ")";
  nlohmann::ordered_json body;
  bool json_ok = true;
  try {
    body = nlohmann::ordered_json::parse(a.body);
  } catch (const nlohmann::json::parse_error&) {
    json_ok = false;
  }
  if (a.status < 200 || a.status > 299) {
    std::string detail;
    if (json_ok && body.is_object() && body.contains("error") && body["error"].is_string()) {
      detail = body["error"].get<std::string>();
    } else {
      detail = a.body.substr(0, 200);
      if (detail.empty()) detail = "(no message)";
    }
    if (a.status == 401 || a.status == 403) {
      detail += token_.empty() ? " (no token sent: see --token-file)" : " (token from " + token_from_ + ")";
    }
    throw std::runtime_error("HTTP " + std::to_string(a.status) + " from " + where + ": " + detail);
  }
  if (!json_ok || !body.is_object()) {
    throw std::runtime_error("the answer from " + where + " is not a JSON object: " + a.body.substr(0, 200));
  }
  return body;
}

nlohmann::ordered_json ApiClient::get(const std::string& path, const Params& params) const {
  return json_of("GET", path, exchange("GET", path, params, nullptr, {}));
}

std::string ApiClient::get_text(const std::string& path, const Params& params) const {
  const Answer a = exchange("GET", path, params, nullptr, {});
  if (a.status != 200) json_of("GET", path, a);  // throws with the server's message
  return a.body;
}

nlohmann::ordered_json ApiClient::send(const std::string& method, const std::string& path,
                                       const nlohmann::ordered_json* body) const {
  const std::string text = body ? body->dump() : std::string();
  return json_of(method, path, exchange(method, path, {}, body ? &text : nullptr, "application/json"));
}

nlohmann::ordered_json ApiClient::send_raw(const std::string& method, const std::string& path, const std::string& body,
                                           const std::string& content_type) const {
  return json_of(method, path, exchange(method, path, {}, &body, content_type));
}

std::string read_token(const std::string& file) {
  std::ifstream in(file);
  if (!in) {
    throw std::runtime_error("cannot read the API token file " + file +
                             " (writes need it; give another with --token-file FILE, or run as a member of group plans)");
  }
  std::string line;
  std::getline(in, line);
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
  while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.erase(0, 1);
  if (line.empty()) throw std::runtime_error("the API token file " + file + " has an empty first line");
  return line;
}

}  // namespace plans::plansctl
