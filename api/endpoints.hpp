// The endpoints beyond the read-only core of api/routes.hpp: the operator's functions (waypoints,
// route, steering, fixes, modes, calibrations) and the exports. Each feature supplies its endpoints
// as path patterns with a handler per method; the server (api/server.hpp) matches them before
// route(), checks the token for writes and the body's size, and turns what a handler throws into
// the error document. Without HTTP: handlers take an ApiRequest and give an ApiReply.
//
// A handler reports bad input by throwing ApiError (status and message, e.g. 400 "lat_deg: 91 is
// outside -90..90"); any other exception is a 500 naming it. Fields reads a JSON body strictly:
// every key it was not asked for is a 400 naming it.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "api/json.hpp"
#include "api/routes.hpp"

namespace plans::api {

inline constexpr std::size_t kMaxJsonBody = 64 * 1024;        // the contract's limit; past it 413
inline constexpr std::size_t kMaxUploadBody = 4 * 1024 * 1024;  // GPX import

// An answer other than 200, thrown from a handler: the server sends {"error": message} with status.
struct ApiError : std::runtime_error {
  ApiError(int code, const std::string& message) : std::runtime_error(message), status(code) {}
  int status;
};
[[noreturn]] void bad_request(const std::string& message);  // throws ApiError 400

using Handler = std::function<ApiReply(const ApiRequest&)>;

struct Endpoint {
  // "/api/v1/waypoints" or with {name} segments, "/api/v1/waypoints/{id}": a segment in braces
  // matches one non-empty path segment, given to the handler in ApiRequest::path_params.
  std::string pattern;
  std::map<std::string, Handler> methods;  // "GET", "POST", "PUT", "DELETE"; HEAD is GET's
  std::size_t max_body = kMaxJsonBody;     // bytes; a larger body is 413
};

class Endpoints {
 public:
  void add(Endpoint endpoint);  // throws std::logic_error for a pattern added twice
  // The endpoint whose pattern matches `path`, its {name} values into path_params; null if none.
  const Endpoint* match(const std::string& path,
                        std::vector<std::pair<std::string, std::string>>& path_params) const;
  // Answers `request` (whose path `endpoint` matched): 405 with Allow for a method it lacks, 413
  // past max_body, ApiError as its status, another exception as 500. Authorization is the
  // server's, before this.
  static ApiReply dispatch(const Endpoint& endpoint, const ApiRequest& request);
  bool empty() const { return list_.empty(); }
  const std::vector<Endpoint>& list() const { return list_; }

 private:
  std::vector<Endpoint> list_;
};

// The body of a write as a JSON value: a 415 unless the Content-Type is application/json (a
// charset parameter allowed), a 400 naming the position for a body that is not JSON.
Json json_body(const ApiRequest& request);

// Reads the keys of a JSON object strictly. Each getter names its key in the 400 it throws: a
// missing required key, a wrong type, a value out of range. done() throws for every key no getter
// asked for ("unknown key 'x' (expected a, b)"). `where` prefixes the key in messages for nested
// objects ("utm.zone").
class Fields {
 public:
  explicit Fields(const Json& object, std::string where = "");  // 400 unless an object
  bool has(std::string_view key) const;
  double number(std::string_view key, double min, double max);
  std::optional<double> optional_number(std::string_view key, double min, double max);
  long long integer(std::string_view key, long long min, long long max);
  std::optional<long long> optional_integer(std::string_view key, long long min, long long max);
  std::string string(std::string_view key, std::size_t max_length = 256);
  std::optional<std::string> optional_string(std::string_view key, std::size_t max_length = 256);
  // One of `choices`; the 400 lists them.
  std::string choice(std::string_view key, const std::vector<std::string>& choices);
  std::optional<std::string> optional_choice(std::string_view key, const std::vector<std::string>& choices);
  bool boolean(std::string_view key);
  std::optional<bool> optional_boolean(std::string_view key);
  // A nested object or array (its keys read with another Fields); null if absent and optional.
  const Json& object(std::string_view key);
  const Json* optional_object(std::string_view key);
  const Json& array(std::string_view key);
  const Json* optional_array(std::string_view key);
  // 400 for the keys not asked for.
  void done() const;
  std::string name(std::string_view key) const;  // "utm.zone"

 private:
  const Json* find(std::string_view key);
  const Json& object_;
  std::string where_;
  std::set<std::string, std::less<>> asked_;
};

}  // namespace plans::api
