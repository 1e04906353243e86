// The stored track as files other programs open: GeoJSON (RFC 7946) and GPX 1.1. Pure formatting
// of track points, and the reading of every /track page between two times through the TrackSource
// (api/track.hpp) that /track reads; the endpoints are api/export_endpoints.hpp.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "api/routes.hpp"
#include "api/track.hpp"

namespace plans::api {

// At most this many points in one export: 2 days of the 1 Hz track, some 19 MB of GPX (110 bytes a
// point) or 44 MB of GeoJSON (260 bytes). Past it the
// export is refused (413) and the user narrows since/until: a whole year's track built in memory
// would stall the daemon's API for everyone.
inline constexpr std::size_t kMaxExportPoints = 172800;

// Every point with since <= time <= until, oldest first, read page by page (kMaxTrackLimit a page,
// following next_since). Throws ApiError 413 naming the bound and the times to narrow when there
// are more than max_points (>= 1); lets the source's own exceptions through.
std::vector<TrackPoint> read_whole_track(const TrackSource& source, const TrackQuery& query,
                                         std::size_t max_points = kMaxExportPoints);

// The title the files carry: "PLANS track" or "PLANS smoothed track".
std::string export_title(bool smoothed);

// RFC 7946 FeatureCollection: first a LineString Feature of the whole track (only with two points
// or more, as a LineString needs), then one Point Feature per point with its properties `time`
// (ISO 8601 UTC, ms), `heading_deg`, `speed_mps`, `sigma_north_m`, `sigma_east_m` (1σ, m; null
// when unknown). Positions are [lon, lat, height_m MSL] with at most 7 decimals (1 cm) for the
// degrees and 3 for the height; a point without a height has [lon, lat]; a point without a
// latitude or longitude is left out. Media type application/geo+json.
std::string track_geojson(const std::vector<TrackPoint>& points, bool smoothed);

// GPX 1.1 (http://www.topografix.com/GPX/1/1): metadata (name, bounds), one trk of one trkseg with
// a trkpt per point (lat, lon attributes; ele (MSL, m), time), in the schema's element order. Points
// without a latitude or longitude are left out. Media type application/gpx+xml.
std::string track_gpx(const std::vector<TrackPoint>& points, bool smoothed);

// Text for XML character data and attribute values: & < > " ' as entities; characters XML 1.0
// does not allow (control characters other than tab, newline, carriage return) dropped.
std::string xml_escape(std::string_view text);

// A number in fixed notation with at most `decimals` decimals, trailing zeros (and a trailing
// point) removed: 25.1234567, 100, -0.5. "-0" is written "0".
std::string fixed(double value, int decimals);

}  // namespace plans::api
