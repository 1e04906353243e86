// plansctl export geojson|gpx: the stored track of a running plansd as a file other programs open
// (GET /api/v1/track.geojson, /api/v1/track.gpx; api/export.hpp), to standard output or --out FILE.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <stdexcept>
#include <string>

#include "tools/cli/args.hpp"
#include "tools/plansctl/client.hpp"
#include "tools/plansctl/commands.hpp"

namespace plans::plansctl {

using cli::Options;
using cli::UsageError;

const char* const export_help = R"(usage: plansctl export geojson|gpx [--since TIME] [--until TIME] [--smoothed]
                      [--out FILE] [--url URL] [--token-file FILE]

The stored track between --since and --until, as one file:
  geojson  RFC 7946 FeatureCollection: a LineString of the track and a Point per second with its
           time, heading, speed and 1σ north/east ([lon, lat, height], 7 decimals at most)
  gpx      GPX 1.1: one trk of one trkseg, a trkpt per second with ele (MSL) and time

  --since TIME       first time to include: ISO 8601 with a zone (2026-01-02T03:04:05Z) or a date
                     (2026-01-02 = midnight UTC); default: the start of the record
  --until TIME       last time to include; default: the end
  --smoothed         the smoothed track `plansctl smooth` wrote, instead of the filter's
  --out FILE         write FILE (replaced once the whole export has arrived) instead of standard
                     output
  --url URL          a running plansd's API (default http://127.0.0.1:8947)
  --token-file FILE  the API token, for a plansd listening on an address that is not loopback

An export holds at most 172800 points (two days at 1 Hz): past that plansd answers 413 and says
which --since/--until to use, and this command fails (exit 1) with that message.
Example: plansctl export gpx --since 2026-07-02 --until 2026-07-03 --out drive.gpx
)";

int run_export(std::span<const std::string> args, const cli::Io& io) {
  const Options opt(args, {"url", "since", "until", "out", "token-file"}, {"smoothed"});
  if (opt.positional().empty()) throw UsageError("export needs a format: geojson or gpx");
  opt.max_positional(1);
  const std::string format = opt.positional()[0];
  if (format != "geojson" && format != "gpx") {
    throw UsageError("export: '" + format + "' is not a format (expected geojson or gpx)");
  }
  // The times go to plansd as given: it validates them as /track does and names what is wrong.
  ApiClient::Params params;
  for (const char* key : {"since", "until"}) {
    if (const auto v = opt.value(key)) params.emplace_back(key, *v);
  }
  if (opt.flag("smoothed")) params.emplace_back("smoothed", "true");
  ApiClient client(parse_api_url(opt.value("url").value_or(kDefaultApiUrl)));
  if (const auto file = opt.value("token-file")) client.set_token(read_token(*file), *file);
  const std::string document = client.get_text("/api/v1/track." + format, params);
  const auto out = opt.value("out");
  if (!out) {
    io.out << document;
    return io.out ? 0 : 1;
  }
  // Beside the target, then renamed: a failed or interrupted export leaves no half file behind.
  const std::filesystem::path target(*out);
  const std::filesystem::path partial = target.string() + ".partial";
  {
    std::ofstream f(partial, std::ios::binary | std::ios::trunc);
    f << document;
    f.close();
    if (!f) {
      std::error_code ec;
      std::filesystem::remove(partial, ec);
      throw std::runtime_error("cannot write " + partial.string());
    }
  }
  std::error_code ec;
  std::filesystem::rename(partial, target, ec);
  if (ec) throw std::runtime_error("cannot rename " + partial.string() + " to " + target.string() + ": " + ec.message());
  io.err << "wrote " << target.string() << " (" << document.size() << " bytes)\n";
  return 0;
}

}  // namespace plans::plansctl
