// plansctl track / fixes / events: the stored record, from a running plansd (--url, the API's
// /track, /fixes, /events) or offline from a database file (--db, the same pages read by
// tools/records), printed as a table, CSV or the API's JSON.
#include <cstdio>
#include <iomanip>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/json.hpp"
#include "api/time.hpp"
#include "tools/cli/args.hpp"
#include "tools/plansctl/client.hpp"
#include "tools/plansctl/commands.hpp"
#include "tools/records/stored_records.hpp"

namespace plans::plansctl {

using cli::Options;
using cli::UsageError;

#define PLANSCTL_RECORD_OPTIONS                                                                        \
  "  --since TIME  first time to include: ISO 8601 with a zone (2026-01-02T03:04:05Z,\n"               \
  "                2026-01-02T05:04:05+02:00) or a date (2026-01-02 = midnight UTC); default: the start\n" \
  "  --until TIME  last time to include; default: the end\n"                                          \
  "  --limit N     at most N rows, 1..10000 (default 1000); when more remain, the --since of the next\n"   \
  "                page is printed (on standard error with --csv)\n"                                   \
  "  --url URL     a running plansd's API, http://HOST[:PORT][/PREFIX] (default http://127.0.0.1:8947)\n" \
  "  --db FILE     read the database file instead (offline: no daemon needed; it may be running)\n"     \
  "  --csv         CSV with a header line (docs/interfaces.md, \"Reading the record\")\n"                \
  "  --json        the API's JSON document (the same with --db)\n"

const char* const track_help = R"(usage: plansctl track [--since TIME] [--until TIME] [--limit N]
                      [--url URL | --db FILE] [--csv | --json]

The stored 1 Hz track (GET /api/v1/track), oldest first.
)" PLANSCTL_RECORD_OPTIONS R"(
CSV columns: time,lat_deg,lon_deg,height_m,heading_deg,speed_mps,sigma_north_m,sigma_east_m (the
same as plansd --replay --track-csv). JSON: {"points": [{time, lat_deg, lon_deg, height_m,
heading_deg, speed_mps, sigma_north_m, sigma_east_m}], "count", "next_since"}.
)";

const char* const fixes_help = R"(usage: plansctl fixes [--since TIME] [--until TIME] [--limit N]
                      [--url URL | --db FILE] [--csv | --json]

Every GNSS and Transit-type fix the filter was given (GET /api/v1/fixes), oldest first: its time (a
Transit-type fix's closest approach), source, position, the 1σ the filter assumed, the innovation
(fix − prediction), the gate's test ratio, and whether it was used or why not.
)" PLANSCTL_RECORD_OPTIONS R"(
CSV columns: time,source,lat_deg,lon_deg,sigma_m,innovation_north_m,innovation_east_m,test_ratio,
accepted,reason (empty where unknown). JSON: {"fixes": [{...}], "count", "next_since"}.
)";

const char* const events_help = R"(usage: plansctl events [--since TIME] [--until TIME] [--limit N]
                      [--url URL | --db FILE] [--csv | --json]

The stored events (GET /api/v1/events), oldest first: restarts, resume or cold start, calibrations,
gyro mode changes, DG resets, sensor faults and recoveries, storage faults, retention's deletions.
)" PLANSCTL_RECORD_OPTIONS R"(
CSV columns: time,kind,detail. JSON: {"events": [{time, kind, detail}], "count", "next_since"}.
)";

#undef PLANSCTL_RECORD_OPTIONS

namespace {

using Json = nlohmann::ordered_json;

enum class Record { track, fixes, events };

struct Query {
  std::optional<bus::UtcTime> since, until;
  int limit = 1000;
};

Query query_of(const Options& opt) {
  Query q;
  for (const char* key : {"since", "until"}) {
    const auto text = opt.value(key);
    if (!text) continue;
    const auto t = api::parse_utc(*text);
    if (!t) {
      throw UsageError(std::string("--") + key + ": '" + *text +
                       "' is not an ISO 8601 time with a zone, such as 2026-01-02T03:04:05Z");
    }
    (std::string(key) == "since" ? q.since : q.until) = t;
  }
  if (const auto limit = opt.optional_number("limit", 1, 10000)) {
    if (*limit != static_cast<double>(static_cast<int>(*limit))) {
      throw UsageError("--limit: '" + *opt.value("limit") + "' is not a whole number");
    }
    q.limit = static_cast<int>(*limit);
  }
  return q;
}

// The page, from the API or from the file: the same document either way.
Json fetch(Record what, const Options& opt, const Query& q) {
  if (const auto db = opt.value("db")) {
    const records::StoredRecords stored(*db);
    switch (what) {
      case Record::track: return api::track_json(stored.query(q.since, q.until, q.limit, false));
      case Record::fixes: return api::fixes_json(stored.query_fixes(q.since, q.until, q.limit));
      case Record::events: return api::events_json(stored.query_events(q.since, q.until, q.limit));
    }
  }
  ApiClient::Params params;
  if (q.since) params.emplace_back("since", api::format_utc(*q.since, 6));
  if (q.until) params.emplace_back("until", api::format_utc(*q.until, 6));
  if (opt.value("limit")) params.emplace_back("limit", std::to_string(q.limit));
  const char* path = what == Record::track ? "/api/v1/track" : what == Record::fixes ? "/api/v1/fixes" : "/api/v1/events";
  return ApiClient(parse_api_url(opt.value("url").value_or(kDefaultApiUrl))).get(path, params);
}

// One column: its JSON key (the CSV header), its table heading and width, and its decimals in the
// table and in the CSV (-1: text or boolean). The track's CSV decimals are plansd --track-csv's.
struct Column {
  const char* key;
  const char* heading;
  int width;  // 0: free text after two spaces, last
  int table_decimals, csv_decimals;
};

std::string cell(const Json& row, const Column& c, bool csv) {
  if (!row.contains(c.key) || row[c.key].is_null()) return csv ? "" : "-";
  const Json& v = row[c.key];
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  const int decimals = csv ? c.csv_decimals : c.table_decimals;
  if (v.is_number() && decimals >= 0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v.get<double>());
    return buf;
  }
  if (v.is_string()) {
    std::string text = v.get<std::string>();
    if (csv && text.find_first_of(",\"\n") != std::string::npos) {  // RFC 4180 quoting
      std::string quoted = "\"";
      for (char ch : text) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
      return quoted + "\"";
    }
    return text;
  }
  return v.dump();
}

std::vector<Column> columns(Record what) {
  switch (what) {
    case Record::track:
      return {{"time", "time", 26, -1, -1},          {"lat_deg", "lat_deg", 12, 6, 7},
              {"lon_deg", "lon_deg", 13, 6, 7},      {"height_m", "height_m", 10, 1, 1},
              {"heading_deg", "heading", 9, 1, 2},   {"speed_mps", "m/s", 8, 2, 2},
              {"sigma_north_m", "sigma_n", 9, 1, 1}, {"sigma_east_m", "sigma_e", 9, 1, 1}};
    case Record::fixes:
      return {{"time", "time", 26, -1, -1},           {"source", "source", 8, -1, -1},
              {"lat_deg", "lat_deg", 12, 6, 7},       {"lon_deg", "lon_deg", 13, 6, 7},
              {"sigma_m", "sigma_m", 9, 1, 2},        {"innovation_north_m", "innov_n_m", 11, 1, 2},
              {"innovation_east_m", "innov_e_m", 11, 1, 2}, {"test_ratio", "ratio", 8, 3, 4},
              {"accepted", "used", 6, -1, -1},        {"reason", "reason", 0, -1, -1}};
    case Record::events:
      return {{"time", "time", 26, -1, -1}, {"kind", "kind", 17, -1, -1}, {"detail", "detail", 0, -1, -1}};
  }
  return {};
}

int run_record(Record what, std::span<const std::string> args, const cli::Io& io) {
  const Options opt(args, {"url", "db", "since", "until", "limit"}, {"json", "csv"});
  opt.max_positional(0);
  if (opt.value("url") && opt.value("db")) throw UsageError("--url and --db exclude each other");
  if (opt.flag("json") && opt.flag("csv")) throw UsageError("--json and --csv exclude each other");
  const Json page = fetch(what, opt, query_of(opt));
  if (opt.flag("json")) {
    io.out << page.dump() << "\n";
    return 0;
  }
  const char* key = what == Record::track ? "points" : what == Record::fixes ? "fixes" : "events";
  const Json rows = page.value(key, Json::array());
  const auto cols = columns(what);
  const bool csv = opt.flag("csv");
  // A table: the first column left-aligned, the others right-aligned in their width; a last
  // column of width 0 (reason, detail) is free text after two spaces.
  auto print = [&](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cols.size(); ++i) {
      if (csv) {
        io.out << (i ? "," : "") << cells[i];
      } else if (cols[i].width == 0) {
        io.out << "  " << cells[i];
      } else {
        io.out << (i == 0 ? std::left : std::right) << std::setw(cols[i].width) << cells[i];
      }
    }
    io.out << "\n";
  };
  std::vector<std::string> cells;
  for (const Column& c : cols) cells.emplace_back(csv ? c.key : c.heading);
  print(cells);
  for (const Json& row : rows) {
    cells.clear();
    for (const Column& c : cols) cells.push_back(cell(row, c, csv));
    print(cells);
  }
  std::ostream& note = csv ? io.err : io.out;
  if (!csv) note << rows.size() << " " << (what == Record::track ? "point" : what == Record::fixes ? "fix" : "event")
                 << (rows.size() == 1 ? "" : what == Record::fixes ? "es" : "s") << "\n";
  if (page.contains("next_since") && page["next_since"].is_string()) {
    note << "more " << key << " follow: plansctl " << (what == Record::track ? "track" : key) << " --since "
         << page["next_since"].get<std::string>() << "\n";
  }
  return 0;
}

}  // namespace

int run_track(std::span<const std::string> args, const cli::Io& io) { return run_record(Record::track, args, io); }
int run_fixes(std::span<const std::string> args, const cli::Io& io) { return run_record(Record::fixes, args, io); }
int run_events(std::span<const std::string> args, const cli::Io& io) { return run_record(Record::events, args, io); }

}  // namespace plans::plansctl
