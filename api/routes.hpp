// The API's request handling, independent of the HTTP library: which path answers what, parameter
// validation and the error documents. The server (api/server.hpp) only adapts HTTP to this.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "api/json.hpp"
#include "api/records.hpp"
#include "api/track.hpp"
#include "bus/snapshot.hpp"

namespace plans::api {

inline constexpr int kDefaultTrackLimit = 1000;  // points per /track page when limit is not given
inline constexpr int kMaxTrackLimit = 10000;

struct ApiRequest {
  using Params = std::vector<std::pair<std::string, std::string>>;
  ApiRequest() = default;
  ApiRequest(std::string method_, std::string path_, Params params_ = {})
      : method(std::move(method_)), path(std::move(path_)), params(std::move(params_)) {}

  std::string method;  // "GET", "POST", …
  std::string path;    // without the query, e.g. "/api/v1/track"
  std::vector<std::pair<std::string, std::string>> params;  // the URL-decoded query
  std::string body;          // the request body (writes), as received
  std::string content_type;  // its Content-Type header, "" when absent
  // The {name} segments of the endpoint's path pattern (api/endpoints.hpp), e.g. {"id", "3"}.
  std::vector<std::pair<std::string, std::string>> path_params;
};

struct ApiReply {
  ApiReply() = default;
  ApiReply(int status_, Json body_, std::string allow_ = {})
      : status(status_), body(std::move(body_)), allow(std::move(allow_)) {}
  // A document that is not JSON (below).
  static ApiReply text(std::string document, std::string type, std::string file = {}) {
    ApiReply r;
    r.raw = std::move(document);
    r.content_type = std::move(type);
    r.filename = std::move(file);
    return r;
  }

  int status = 200;
  Json body;           // an object; {"error": "..."} when status >= 400 (unless `raw` is set)
  std::string allow;   // the Allow header of a 405 ("GET, HEAD"), empty otherwise
  // A document that is not JSON (GPX, GeoJSON with its own type): sent as is with `content_type`
  // instead of `body`; `filename` (optional) becomes a Content-Disposition attachment name.
  std::optional<std::string> raw;
  std::string content_type;
  std::string filename;
};

// The parameters of /track (and of /fixes, /events and the track exports): since and until (ISO
// 8601 with a zone), limit (1..kMaxTrackLimit), smoothed (true or false).
struct TrackQuery {
  std::optional<bus::UtcTime> since, until;
  int limit = kDefaultTrackLimit;
  bool smoothed = false;
};
// The query, or the 400 reply naming the parameter that is wrong (unknown, repeated, malformed,
// since after until). with_limit = false: `limit` is an unknown parameter (the exports read every
// page themselves).
std::variant<TrackQuery, ApiReply> parse_track_query(const ApiRequest& request, bool with_limit = true);

// Answers one request from the latest snapshot (and the track source, which may be null when no
// storage is configured). Never throws for anything a client can send: unknown path → 404, a known
// path with another method than GET/HEAD → 405, bad /track parameters → 400 naming the parameter,
// no snapshot yet or no track storage → 503, a failing track source → 500 with its message.
// Only reads the publisher's shared snapshot, so it never blocks the filter thread.
// /fixes and /events read `records` (null: 503 "no storage configured"), with /track's parameters.
ApiReply route(const ApiRequest& request, const bus::SnapshotPublisher& publisher,
               const TrackSource* track, const RecordSource* records = nullptr);

// True for the paths the API serves (whatever the method).
bool is_api_path(const std::string& path);
// Those paths, for the OpenAPI document's test (every one is documented).
std::vector<std::string> api_paths();

}  // namespace plans::api
