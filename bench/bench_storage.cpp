// Storage: how many track rows a second the Writer sustains (pushed as fast as possible, each batch
// committed before the next is timed), and how big a day of track and snapshots is on disk.
#include <benchmark/benchmark.h>
#include <stdlib.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "bench/scratch_dir.hpp"
#include "storage/schema.hpp"
#include "storage/writer.hpp"

namespace {

using namespace plans::storage;
namespace fs = std::filesystem;

using plans::bench::ScratchDir;

UtcTime start_time() { return UtcTime(std::chrono::seconds(1767225600)); }  // 2026-01-01T00:00:00Z

// A realistic 1 Hz track point: a vehicle driving north-east near 78° N.
TrackRow track_point(std::int64_t i) {
  TrackRow r;
  r.time = start_time() + std::chrono::seconds(i);
  r.lat_deg = 78.2 + 2.5e-5 * static_cast<double>(i) / 60.0;
  r.lon_deg = 15.6 + 7.0e-5 * static_cast<double>(i) / 60.0;
  r.height_m = 40.0 + 10.0 * std::sin(static_cast<double>(i) / 600.0);
  r.heading_deg = 45.0 + 0.01 * static_cast<double>(i % 100);
  r.speed_mps = 4.2;
  r.vn_mps = 2.97;
  r.ve_mps = 2.97;
  r.sigma_north_m = 25.0 + 1e-4 * static_cast<double>(i % 3600);
  r.sigma_east_m = 27.0 + 1e-4 * static_cast<double>(i % 3600);
  r.sigma_height_m = 12.5;
  r.sigma_heading_deg = 0.2;
  r.gyro_mode = "gyrocompass";
  r.status = "ok";
  return r;
}

SnapshotRow snapshot(std::int64_t i) {
  SnapshotRow s;
  s.time = start_time() + std::chrono::seconds(i);
  s.vehicle_id = "BV206-7";
  s.config_fingerprint = "0123456789abcdef";
  s.state.time_s = static_cast<double>(i);
  s.state.position = {1.365, 0.272, 40.0};
  s.state.metres_per_pulse = 0.84;
  for (int r = 0; r < plans::nav::kStates; ++r) {
    s.state.x(r) = 1e-3 * (r + 1) * std::cos(static_cast<double>(i + r));
    for (int c = 0; c < plans::nav::kStates; ++c) s.state.P(r, c) = (r == c ? 1.0 : 0.01) / (1.0 + r + c);
  }
  s.calibration.push_back({CalibrationKind::odometer_scale, {0.84}, start_time(), "survey drive"});
  s.calibration.push_back({CalibrationKind::magnetic, {0.01, 0.002, -0.003, 0.0004, 0.0005, 0.2}, start_time(),
                           "calibration circle"});
  return s;
}

// Sustained rate: each iteration pushes a batch as fast as the loop can, then waits for it to be
// committed, so the time counts the disk as well as the push.
void BM_WriterSustainedTrackRows(benchmark::State& state) {
  ScratchDir dir;
  const auto batch = static_cast<std::int64_t>(state.range(0));
  WriterOptions o;
  o.database = dir / "plans.db";
  Writer writer(o);
  writer.flush();
  std::int64_t i = 0;
  for (auto _ : state) {
    for (std::int64_t k = 0; k < batch; ++k) writer.push(track_point(i++));
    if (!writer.flush(std::chrono::seconds(60))) state.SkipWithError("flush timed out");
  }
  const WriterStatus s = writer.status();
  state.SetItemsProcessed(i);
  state.counters["dropped"] = static_cast<double>(s.dropped_rows);
  state.counters["transactions"] = static_cast<double>(s.transactions);
  if (!s.ok) state.SkipWithError(s.fault_detail.c_str());
}
// Real time: the work is on the writer thread, the timing thread only pushes and waits.
BENCHMARK(BM_WriterSustainedTrackRows)->Arg(1000)->Arg(10000)->UseRealTime()->Unit(benchmark::kMillisecond);

// The cost of push() alone, what the filter thread pays per row.
void BM_WriterPush(benchmark::State& state) {
  ScratchDir dir;
  WriterOptions o;
  o.database = dir / "plans.db";
  Writer writer(o);
  std::int64_t i = 0;
  const TrackRow row = track_point(0);
  for (auto _ : state) {
    writer.push(row);
    ++i;
  }
  state.SetItemsProcessed(i);
}
BENCHMARK(BM_WriterPush);

// 24 h at 1 Hz: 86 400 track rows and a snapshot a minute (1 440), through the Writer, as on disk
// after the final checkpoint.
void BM_DayOfTrackFileSize(benchmark::State& state) {
  for (auto _ : state) {
    ScratchDir dir;
    const fs::path path = dir / "plans.db";
    {
      WriterOptions o;
      o.database = path;
      Writer writer(o);
      for (std::int64_t t = 0; t < 86400; ++t) {
        writer.push(track_point(t));
        if (t % 60 == 0) {
          writer.push(snapshot(t));
          writer.flush();  // one snapshot per commit: none is superseded before it is written
        }
      }
      writer.flush();
    }
    { open_or_create(path).db.exec("PRAGMA wal_checkpoint(TRUNCATE)"); }
    const auto bytes = static_cast<double>(fs::file_size(path));
    state.counters["file_MiB"] = bytes / (1024.0 * 1024.0);
    state.counters["bytes_per_track_row"] = bytes / 86400.0;
    std::printf("24 h (86 400 track rows + 1 440 snapshots): %.1f MiB (%.0f bytes per track row)\n",
                bytes / (1024.0 * 1024.0), bytes / 86400.0);
  }
}
BENCHMARK(BM_DayOfTrackFileSize)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
