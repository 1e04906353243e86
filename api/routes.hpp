// The API's request handling, independent of the HTTP library: which path answers what, parameter
// validation and the error documents. The server (api/server.hpp) only adapts HTTP to this.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "api/json.hpp"
#include "api/records.hpp"
#include "api/track.hpp"
#include "bus/snapshot.hpp"

namespace plans::api {

inline constexpr int kDefaultTrackLimit = 1000;  // points per /track page when limit is not given
inline constexpr int kMaxTrackLimit = 10000;

struct ApiRequest {
  std::string method;  // "GET", "POST", …
  std::string path;    // without the query, e.g. "/api/v1/track"
  std::vector<std::pair<std::string, std::string>> params;  // the URL-decoded query
};

struct ApiReply {
  int status = 200;
  Json body;           // always an object; {"error": "..."} when status >= 400
  std::string allow;   // the Allow header of a 405 ("GET, HEAD"), empty otherwise
};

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

}  // namespace plans::api
