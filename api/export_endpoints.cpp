#include "api/export_endpoints.hpp"

#include <exception>
#include <string>
#include <variant>

namespace plans::api {

namespace {

using Formatter = std::string (*)(const std::vector<TrackPoint>&, bool);

Endpoint export_endpoint(const std::string& extension, const std::string& media_type, Formatter format,
                         const TrackSource* track, std::size_t max_points) {
  Endpoint endpoint;
  endpoint.pattern = "/api/v1/track." + extension;
  endpoint.methods["GET"] = [=](const ApiRequest& request) {
    auto parsed = parse_track_query(request, false);
    if (auto* bad = std::get_if<ApiReply>(&parsed)) return std::move(*bad);
    const TrackQuery& q = std::get<TrackQuery>(parsed);
    if (!track) throw ApiError(503, "no track storage configured");
    std::vector<TrackPoint> points;
    try {
      points = read_whole_track(*track, q, max_points);
    } catch (const ApiError&) {
      throw;
    } catch (const std::exception& e) {
      throw ApiError(500, std::string("track storage failed: ") + e.what());
    }
    return ApiReply::text(format(points, q.smoothed), media_type,
                          std::string(q.smoothed ? "plans-track-smoothed." : "plans-track.") + extension);
  };
  return endpoint;
}

}  // namespace

std::vector<Endpoint> track_export_endpoints(const TrackSource* track, std::size_t max_points) {
  return {export_endpoint("geojson", "application/geo+json", &track_geojson, track, max_points),
          export_endpoint("gpx", "application/gpx+xml", &track_gpx, track, max_points)};
}

}  // namespace plans::api
