#include "api/export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "api/endpoints.hpp"
#include "api/time.hpp"

namespace plans::api {

namespace {

bool has_position(const TrackPoint& p) { return std::isfinite(p.lat_deg) && std::isfinite(p.lon_deg); }

// A JSON number, or null for NaN and infinities (which JSON cannot hold).
std::string json_number(double v, int decimals) { return std::isfinite(v) ? fixed(v, decimals) : "null"; }

// [lon, lat, height]: the order RFC 7946 §3.1.1 prescribes. 7 decimals of a degree are 1.1 cm.
std::string position(const TrackPoint& p) {
  std::string s = "[" + fixed(p.lon_deg, 7) + "," + fixed(p.lat_deg, 7);
  if (std::isfinite(p.height_m)) s += "," + fixed(p.height_m, 3);
  return s + "]";
}

}  // namespace

std::string fixed(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') break;
        out += c;
    }
  }
  return out;
}

std::string export_title(bool smoothed) { return smoothed ? "PLANS smoothed track" : "PLANS track"; }

std::vector<TrackPoint> read_whole_track(const TrackSource& source, const TrackQuery& query,
                                         std::size_t max_points) {
  std::vector<TrackPoint> points;
  std::optional<bus::UtcTime> since = query.since;
  for (;;) {
    TrackPage page = source.query(since, query.until, kMaxTrackLimit, query.smoothed);
    points.insert(points.end(), page.points.begin(), page.points.end());
    if (points.size() > max_points) {
      const bus::UtcTime last_kept = points[max_points - 1].time;
      throw ApiError(413, "the export would hold more than " + std::to_string(max_points) +
                              " points: narrow since/until (the first " + std::to_string(max_points) +
                              " end at until=" + format_utc(last_kept, 6) + "; export the rest from since=" +
                              format_utc(points[max_points].time, 6) + ")");
    }
    // A page that stopped at its limit names where the next starts; one that did not was the last.
    if (!page.next_since || page.points.empty()) break;
    since = page.next_since;
  }
  return points;
}

std::string track_geojson(const std::vector<TrackPoint>& points, bool smoothed) {
  std::vector<const TrackPoint*> placed;
  for (const auto& p : points) {
    if (has_position(p)) placed.push_back(&p);
  }
  std::string s = "{\"type\":\"FeatureCollection\",\"features\":[";
  bool first = true;
  if (placed.size() >= 2) {
    s += "{\"type\":\"Feature\",\"geometry\":{\"type\":\"LineString\",\"coordinates\":[";
    for (std::size_t i = 0; i < placed.size(); ++i) s += (i ? "," : "") + position(*placed[i]);
    s += "]},\"properties\":{\"name\":\"" + export_title(smoothed) + "\",\"smoothed\":" +
         (smoothed ? "true" : "false") + ",\"start\":\"" + format_utc(placed.front()->time) +
         "\",\"end\":\"" + format_utc(placed.back()->time) + "\",\"count\":" + std::to_string(placed.size()) + "}}";
    first = false;
  }
  for (const TrackPoint* p : placed) {
    s += first ? "" : ",";
    first = false;
    s += "{\"type\":\"Feature\",\"geometry\":{\"type\":\"Point\",\"coordinates\":" + position(*p) +
         "},\"properties\":{\"time\":\"" + format_utc(p->time) + "\",\"heading_deg\":" +
         json_number(p->heading_deg, 3) + ",\"speed_mps\":" + json_number(p->speed_mps, 3) +
         ",\"sigma_north_m\":" + json_number(p->sigma_north_m, 3) +
         ",\"sigma_east_m\":" + json_number(p->sigma_east_m, 3) + "}}";
  }
  return s + "]}\n";
}

std::string track_gpx(const std::vector<TrackPoint>& points, bool smoothed) {
  const std::string title = xml_escape(export_title(smoothed));
  std::string s =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<gpx version=\"1.1\" creator=\"plansd\" xmlns=\"http://www.topografix.com/GPX/1/1\" "
      "xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
      "xsi:schemaLocation=\"http://www.topografix.com/GPX/1/1 http://www.topografix.com/GPX/1/1/gpx.xsd\">\n"
      " <metadata>\n  <name>" + title + "</name>\n";
  double min_lat = 90, max_lat = -90, min_lon = 180, max_lon = -180;
  bool any = false;
  for (const auto& p : points) {
    if (!has_position(p)) continue;
    any = true;
    min_lat = std::min(min_lat, p.lat_deg);
    max_lat = std::max(max_lat, p.lat_deg);
    min_lon = std::min(min_lon, p.lon_deg);
    max_lon = std::max(max_lon, p.lon_deg);
  }
  // metadataType's order: name, desc, author, copyright, link, time, keywords, bounds.
  if (any) {
    s += "  <bounds minlat=\"" + fixed(min_lat, 7) + "\" minlon=\"" + fixed(min_lon, 7) + "\" maxlat=\"" +
         fixed(max_lat, 7) + "\" maxlon=\"" + fixed(max_lon, 7) + "\"/>\n";
  }
  s += " </metadata>\n <trk>\n  <name>" + title + "</name>\n  <trkseg>\n";
  for (const auto& p : points) {
    if (!has_position(p)) continue;
    // wptType's order: ele, time, then the rest (none written).
    s += "   <trkpt lat=\"" + fixed(p.lat_deg, 7) + "\" lon=\"" + fixed(p.lon_deg, 7) + "\">";
    if (std::isfinite(p.height_m)) s += "<ele>" + fixed(p.height_m, 3) + "</ele>";
    s += "<time>" + format_utc(p.time) + "</time></trkpt>\n";
  }
  return s + "  </trkseg>\n </trk>\n</gpx>\n";
}

}  // namespace plans::api
