#include "api/routes.hpp"

#include <array>
#include <charconv>
#include <exception>
#include <optional>
#include <variant>
#include <string_view>

#include "api/openapi.hpp"
#include "api/time.hpp"

namespace plans::api {

namespace {

constexpr std::string_view kPosition = "/api/v1/position";
constexpr std::string_view kState = "/api/v1/state";
constexpr std::string_view kHealth = "/api/v1/health";
constexpr std::string_view kTrack = "/api/v1/track";
constexpr std::string_view kFixes = "/api/v1/fixes";
constexpr std::string_view kEvents = "/api/v1/events";
constexpr std::string_view kStream = "/api/v1/stream";  // answered by the server itself (api/stream.hpp)
constexpr std::string_view kMetrics = "/metrics";     // answered by the server itself (api/metrics.hpp)
constexpr std::string_view kOpenApi = "/api/v1/openapi.json";  // api/openapi.json, built in
constexpr std::array<std::string_view, 9> kPaths{kPosition, kState,  kHealth,  kTrack,  kFixes,
                                                 kEvents,   kStream, kMetrics, kOpenApi};

ApiReply error(int status, std::string_view message) { return {status, error_json(message), {}}; }

std::optional<int> parse_int(std::string_view text) {
  int v = 0;
  const char* first = text.data();
  const char* last = first + text.size();
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc{} || ptr != last || first == last) return std::nullopt;
  return v;
}

}  // namespace

std::variant<TrackQuery, ApiReply> parse_track_query(const ApiRequest& request, bool with_limit) {
  TrackQuery q;
  bool seen_since = false, seen_until = false, seen_limit = false, seen_smoothed = false;
  for (const auto& [key, value] : request.params) {
    bool* seen = key == "since" ? &seen_since : key == "until" ? &seen_until
                 : key == "limit" && with_limit ? &seen_limit : key == "smoothed" ? &seen_smoothed : nullptr;
    if (!seen) {
      return error(400, "unknown parameter '" + key + "' (expected since, until, " +
                            (with_limit ? "limit or smoothed)" : "or smoothed)"));
    }
    if (*seen) return error(400, "parameter '" + key + "' given more than once");
    *seen = true;
    if (key == "limit") {
      const auto limit = parse_int(value);
      if (!limit || *limit < 1 || *limit > kMaxTrackLimit) {
        return error(400, "limit: '" + value + "' is not an integer in 1.." +
                              std::to_string(kMaxTrackLimit));
      }
      q.limit = *limit;
      continue;
    }
    if (key == "smoothed") {
      if (value != "true" && value != "false") {
        return error(400, "smoothed: '" + value + "' is not true or false");
      }
      q.smoothed = value == "true";
      continue;
    }
    const auto t = parse_utc(value);
    if (!t) {
      return error(400, key + ": '" + value +
                            "' is not an ISO 8601 time with a zone, such as 2026-01-02T03:04:05Z");
    }
    (key == "since" ? q.since : q.until) = t;
  }
  if (q.since && q.until && *q.since > *q.until) {
    return error(400, "since (" + format_utc(*q.since, 6) + ") is after until (" +
                          format_utc(*q.until, 6) + ")");
  }
  return q;
}

namespace {

ApiReply track_reply(const ApiRequest& request, const TrackSource* track) {
  auto parsed = parse_track_query(request);
  if (auto* bad = std::get_if<ApiReply>(&parsed)) return std::move(*bad);
  const TrackQuery& q = std::get<TrackQuery>(parsed);
  if (!track) return error(503, "no track storage configured");
  try {
    return {200, track_json(track->query(q.since, q.until, q.limit, q.smoothed)), {}};
  } catch (const std::exception& e) {
    return error(500, std::string("track storage failed: ") + e.what());
  }
}

// /fixes and /events: /track's parameters, the stored records.
ApiReply records_reply(const ApiRequest& request, const RecordSource* records) {
  auto parsed = parse_track_query(request);
  if (auto* bad = std::get_if<ApiReply>(&parsed)) return std::move(*bad);
  const TrackQuery& q = std::get<TrackQuery>(parsed);
  const bool fixes = request.path == kFixes;
  if (!records) return error(503, std::string("no storage configured: no ") + (fixes ? "fixes" : "events"));
  try {
    if (fixes) return {200, fixes_json(records->query_fixes(q.since, q.until, q.limit)), {}};
    return {200, events_json(records->query_events(q.since, q.until, q.limit)), {}};
  } catch (const std::exception& e) {
    return error(500, std::string(fixes ? "fixes" : "events") + " storage failed: " + e.what());
  }
}

}  // namespace

std::vector<std::string> api_paths() { return {kPaths.begin(), kPaths.end()}; }

bool is_api_path(const std::string& path) {
  for (const auto p : kPaths) {
    if (path == p) return true;
  }
  return false;
}

ApiReply route(const ApiRequest& request, const bus::SnapshotPublisher& publisher,
               const TrackSource* track, const RecordSource* records) {
  if (!is_api_path(request.path)) {
    return error(404, "no such endpoint: " + request.path +
                          " (the API serves /api/v1/position, /state, /health, /track, /fixes, /events and "
                          "more: GET /api/v1/openapi.json lists every endpoint)");
  }
  if (request.method != "GET" && request.method != "HEAD") {
    ApiReply r = error(405, "method " + request.method + " is not allowed on " + request.path +
                                " (use GET)");
    r.allow = "GET, HEAD";
    return r;
  }
  if (request.path == kOpenApi) return ApiReply::text(std::string(openapi_document()), "application/json");
  if (request.path == kTrack) return track_reply(request, track);
  if (request.path == kFixes || request.path == kEvents) return records_reply(request, records);

  // One load of the shared pointer: the document is built from one consistent snapshot.
  const std::shared_ptr<const bus::Snapshot> s = publisher.latest();
  if (!s) return error(503, "no solution yet");
  // Until the filter has a start position there is no position to give (health says why).
  if (!s->initialised && request.path != kHealth) {
    std::string why;
    for (const auto& p : s->problems) why += (why.empty() ? "" : "; ") + p;
    return error(503, "no solution yet: " + (why.empty() ? std::string("starting") : why));
  }
  if (request.path == kPosition) return {200, position_json(*s), {}};
  if (request.path == kState) return {200, state_json(*s), {}};
  return {200, health_json(*s), {}};
}

}  // namespace plans::api
