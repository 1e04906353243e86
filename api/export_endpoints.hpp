// GET /api/v1/track.geojson and /api/v1/track.gpx (docs: api/README.md, "Exports"): the stored
// track between since and until (smoothed=true: the smoother's), as one file, formatted by
// api/export.hpp. The parameters are /track's (parse_track_query) without limit.
#pragma once

#include <cstddef>
#include <vector>

#include "api/endpoints.hpp"
#include "api/export.hpp"
#include "api/track.hpp"

namespace plans::api {

// The two endpoints, reading `track` (null: no storage, 503), which must outlive the server.
// 400 for a bad parameter (named), 413 past max_points, 500 a failing source.
std::vector<Endpoint> track_export_endpoints(const TrackSource* track, std::size_t max_points = kMaxExportPoints);

}  // namespace plans::api
