// plansctl smooth: the fixed-interval (Rauch–Tung–Striebel) smoother over what plansd stored
// (filter/smoother.hpp), written back beside the filter's track and optionally as CSV.
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <string>
#include <vector>

#include "api/time.hpp"
#include "daemon/core/filter_core.hpp"
#include "filter/smoother.hpp"
#include "storage/reader.hpp"
#include "storage/smoothed_track.hpp"
#include "tools/cli/args.hpp"
#include "tools/plansctl/calibration.hpp"
#include "tools/plansctl/commands.hpp"

namespace plans::plansctl {

using cli::Options;
using cli::UsageError;

const char* const smooth_help = R"(usage: plansctl smooth [--db FILE] [--since TIME] [--until TIME] [--csv OUT]

The best estimate of where the vehicle was: a fixed-interval Rauch–Tung–Striebel smoother over the
filter's record that plansd stores as it runs, so that every moment uses the fixes that came after
it as well as those before (docs/smoother.md). The filter's own track saw-tooths between Transit
fixes tens of minutes apart; the smoothed track does not. plansd may still be running: what it has
stored so far is smoothed (the last second it has not yet committed is not).

The smoothed track goes into the database beside the filter's (table smoothed_track, replacing any
smoothed rows in the same time span), where GET /api/v1/track?smoothed=true serves it.
  --db FILE     plansd's database (default /var/lib/plans/plans.db); it must exist
  --since TIME  smooth only what was stored at or after TIME (ISO 8601 with a zone, or a date)
  --until TIME  ... and at or before TIME
  --csv OUT     also write the smoothed track as CSV, the header of plansd --track-csv ("-": stdout)
A summary (intervals read, runs, epochs written, time taken) goes to standard error.
Exit status: 0 done, 1 the database cannot be read or written or holds nothing to smooth, 2 bad usage.
)";

namespace {

std::optional<bus::UtcTime> time_option(const Options& opt, const std::string& name) {
  const auto v = opt.value(name);
  if (!v) return std::nullopt;
  const auto t = api::parse_utc(*v);
  if (!t) throw UsageError("--" + name + ": '" + *v + "' is not an ISO 8601 time with a zone, such as 2026-01-02T03:04:05Z");
  return t;
}

storage::TrackRow track_row(storage::UtcTime time, const std::string& status, const nav::EpochSolution& s,
                            const nav::StateMatrix& p) {
  constexpr double deg = geodesy::deg;
  storage::TrackRow r;
  r.time = time;
  r.lat_deg = s.lat_rad / deg;
  r.lon_deg = s.lon_rad / deg;
  r.height_m = s.height_m;
  r.heading_deg = std::fmod(std::fmod(s.heading_rad / deg, 360.0) + 360.0, 360.0);
  r.speed_mps = std::abs(s.speed_mps);
  r.vn_mps = s.speed_mps * std::cos(s.heading_rad);
  r.ve_mps = s.speed_mps * std::sin(s.heading_rad);
  r.sigma_north_m = std::sqrt(p(nav::kNorth, nav::kNorth));
  r.sigma_east_m = std::sqrt(p(nav::kEast, nav::kEast));
  r.sigma_height_m = std::sqrt(p(nav::kMapHeight, nav::kMapHeight));
  r.sigma_heading_deg = std::sqrt(p(nav::kGyroHeading, nav::kGyroHeading)) / deg;
  r.gyro_mode = std::string(storage::gyro_mode_name(s.mode));
  r.status = status;
  return r;
}

daemon::TrackPoint track_point(const storage::TrackRow& r) {
  daemon::TrackPoint p;
  p.time = r.time;
  p.lat_deg = r.lat_deg, p.lon_deg = r.lon_deg, p.height_m = r.height_m;
  p.heading_deg = r.heading_deg, p.speed_mps = r.speed_mps;
  p.sigma_north_m = r.sigma_north_m, p.sigma_east_m = r.sigma_east_m;
  return p;
}

}  // namespace

int run_smooth(std::span<const std::string> args, const cli::Io& io) {
  const Options opt(args, {"db", "since", "until", "csv"}, {});
  opt.max_positional(0);
  const std::string db = opt.value("db").value_or(kDefaultDatabase);
  if (db.empty()) throw UsageError("--db: expected a file, got ''");
  const auto since = time_option(opt, "since");
  const auto until = time_option(opt, "until");
  if (since && until && *since > *until) throw UsageError("--since is after --until");
  const auto csv = opt.value("csv");
  if (csv && csv->empty()) throw UsageError("--csv: expected a file or '-', got ''");

  const auto started = std::chrono::steady_clock::now();
  const storage::Reader reader(db);
  // The steps for chain_indices() and smooth(); each row's UTC and health beside them.
  struct Stored {
    std::optional<storage::UtcTime> time;
    std::string status;
  };
  std::vector<nav::SmootherStep> steps;
  std::vector<Stored> stored;
  reader.each_smoother_step(since, until, [&](storage::SmootherStepRow&& r) {
    steps.push_back(r.step);
    stored.push_back({r.time, std::move(r.status)});
  });
  const auto read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  std::vector<storage::TrackRow> rows;
  std::size_t runs = 0;
  for (const auto& indices : nav::chain_indices(steps)) {
    ++runs;
    const auto epochs = nav::smooth(steps, indices);
    for (std::size_t k = 0; k < indices.size(); ++k) {
      const auto& row = stored[indices[k]];
      if (!row.time) continue;  // before the receiver gave UTC: no time to put it at
      auto r = track_row(*row.time, row.status, nav::smoothed_solution(steps[indices[k]].solution, epochs[k]),
                         epochs[k].p_smoothed);
      if (!rows.empty() && rows.back().time >= r.time) {
        // Two epochs at one UTC (an update closed an interval at the same moment): keep the later.
        if (rows.back().time == r.time) rows.back() = r;
        continue;
      }
      rows.push_back(std::move(r));
    }
  }
  if (rows.empty()) {
    io.err << "plansctl smooth: " << db << " holds nothing to smooth"
           << (since || until ? " in that time span" : "") << " (" << stored.size()
           << " stored intervals; plansd stores them from schema version 3 on)\n";
    return 1;
  }
  const auto smoothed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const auto replaced = storage::replace_smoothed_track(db, rows);
  const auto total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  if (csv) {
    std::ofstream file;
    if (*csv != "-") {
      file.open(*csv);
      if (!file) throw std::runtime_error("cannot write " + *csv);
    }
    std::ostream& out = *csv == "-" ? io.out : file;
    out << daemon::track_csv_header() << "\n";
    for (const auto& r : rows) out << daemon::track_csv_line(track_point(r)) << "\n";
    if (!out) throw std::runtime_error("cannot write " + *csv);
  }
  io.err << std::fixed << std::setprecision(2) << "plansctl smooth: " << stored.size() << " stored intervals, "
         << runs << (runs == 1 ? " run" : " runs") << ", " << rows.size() << " smoothed points from "
         << api::format_utc(rows.front().time, 0) << " to " << api::format_utc(rows.back().time, 0)
         << " written to smoothed_track (" << replaced << " replaced); read " << read_s << " s, smoothed "
         << smoothed_s - read_s << " s, stored " << total_s - smoothed_s << " s\n";
  return 0;
}

}  // namespace plans::plansctl
