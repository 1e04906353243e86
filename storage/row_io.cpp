#include "storage/row_io.hpp"

#include <array>
#include <bit>
#include <cstring>
#include <stdexcept>

namespace plans::storage {
namespace {

std::string insert_sql(std::string_view table, std::string_view columns, int n) {
  std::string sql = "INSERT INTO " + std::string(table) + " (" + std::string(columns) + ") VALUES (";
  for (int i = 1; i <= n; ++i) sql += (i > 1 ? ", ?" : "?") + std::to_string(i);
  return sql + ")";
}

[[noreturn]] void bad(const Statement& s, std::string_view table, const std::string& what) {
  throw StorageError(std::string(table) + " row: " + what, 0, 0, s.path(), s.sql());
}

std::vector<double> doubles(const Statement& s, int column, std::size_t expected, std::string_view table,
                            std::string_view name) {
  const std::vector<std::byte> blob = s.column_blob(column);
  if (blob.size() != expected * 8) {
    bad(s, table, std::string(name) + " has " + std::to_string(blob.size()) + " bytes, expected " +
                      std::to_string(expected * 8));
  }
  return decode_doubles(blob);
}

std::array<double, nav::kStates * nav::kStates> row_major(const nav::StateMatrix& p) {
  std::array<double, nav::kStates * nav::kStates> out{};
  for (int i = 0; i < nav::kStates; ++i) {
    for (int j = 0; j < nav::kStates; ++j) out[static_cast<std::size_t>(i * nav::kStates + j)] = p(i, j);
  }
  return out;
}

constexpr std::string_view kCalibrationInsert = "kind, coefficients, obtained_us, method";

// A block of the step's blob: the mask of non-zero values, then the values (little-endian).
void put_u64(std::vector<std::byte>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::byte>((v >> (8 * i)) & 0xff));
}
void put_block(std::vector<std::byte>& out, const double* values, int n) {
  std::uint64_t mask = 0;
  for (int i = 0; i < n; ++i) {
    if (values[i] != 0.0 || std::signbit(values[i])) mask |= std::uint64_t{1} << i;
  }
  put_u64(out, mask);
  for (int i = 0; i < n; ++i) {
    if (mask & (std::uint64_t{1} << i)) put_u64(out, std::bit_cast<std::uint64_t>(values[i]));
  }
}

class BlockReader {
 public:
  explicit BlockReader(std::span<const std::byte> blob) : blob_(blob) {}
  void block(double* values, int n) {
    const std::uint64_t mask = u64();
    for (int i = 0; i < n; ++i) values[i] = mask & (std::uint64_t{1} << i) ? std::bit_cast<double>(u64()) : 0.0;
  }
  bool done() const { return at_ == blob_.size(); }

 private:
  std::uint64_t u64() {
    if (blob_.size() - at_ < 8) throw std::invalid_argument("smoother step blob too short");
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= std::to_integer<std::uint64_t>(blob_[at_ + static_cast<std::size_t>(i)]) << (8 * i);
    at_ += 8;
    return v;
  }
  std::span<const std::byte> blob_;
  std::size_t at_ = 0;
};

constexpr int kUpper = nav::kStates * (nav::kStates + 1) / 2;
std::array<double, kUpper> upper(const nav::StateMatrix& p) {
  std::array<double, kUpper> out{};
  std::size_t k = 0;
  for (int i = 0; i < nav::kStates; ++i) {
    for (int j = i; j < nav::kStates; ++j) out[k++] = p(i, j);
  }
  return out;
}
nav::StateMatrix symmetric(const std::array<double, kUpper>& u) {
  nav::StateMatrix p;
  std::size_t k = 0;
  for (int i = 0; i < nav::kStates; ++i) {
    for (int j = i; j < nav::kStates; ++j) p(i, j) = p(j, i) = u[k++];
  }
  return p;
}

}  // namespace

RowInserter::RowInserter(Database& db)
    : db_(db),
      track_(db, insert_sql("track", kTrackColumns, 14)),
      snapshot_(db, insert_sql("snapshots", kSnapshotColumns.substr(4), 14)),  // without "id, "
      snapshot_calibration_(db, insert_sql("snapshot_calibration",
                                           "snapshot_id, " + std::string(kCalibrationInsert), 5)),
      fix_(db, insert_sql("fixes", kFixColumns, 10)),
      event_(db, insert_sql("events", kEventColumns, 3)),
      calibration_(db, insert_sql("calibration", kCalibrationInsert, 4)),
      step_(db, insert_sql("smoother_steps", kSmootherStepColumns, 14)),
      smoothed_(db, insert_sql("smoothed_track", kTrackColumns, 14)) {}

std::vector<std::byte> encode_step(const nav::SmootherStep& s) {
  std::vector<std::byte> out;
  out.reserve(1200);
  // Φ row-major, as the other matrices of the schema.
  std::array<double, nav::kStates * nav::kStates> phi{};
  for (int i = 0; i < nav::kStates; ++i) {
    for (int j = 0; j < nav::kStates; ++j) phi[static_cast<std::size_t>(i * nav::kStates + j)] = s.phi(i, j);
  }
  put_block(out, phi.data(), nav::kStates * nav::kStates);
  put_block(out, s.x_pred.data(), nav::kStates);
  put_block(out, upper(s.p_pred).data(), kUpper);
  if (s.updated) {
    put_block(out, s.x_post.data(), nav::kStates);
    put_block(out, upper(s.p_post).data(), kUpper);
    put_block(out, s.x.data(), nav::kStates);
  }
  return out;
}

void decode_step(std::span<const std::byte> blob, nav::SmootherStep& s) {
  BlockReader r(blob);
  std::array<double, nav::kStates * nav::kStates> phi{};
  r.block(phi.data(), nav::kStates * nav::kStates);
  for (int i = 0; i < nav::kStates; ++i) {
    for (int j = 0; j < nav::kStates; ++j) s.phi(i, j) = phi[static_cast<std::size_t>(i * nav::kStates + j)];
  }
  r.block(s.x_pred.data(), nav::kStates);
  std::array<double, kUpper> u{};
  r.block(u.data(), kUpper);
  s.p_pred = symmetric(u);
  if (s.updated) {
    r.block(s.x_post.data(), nav::kStates);
    r.block(u.data(), kUpper);
    s.p_post = symmetric(u);
    r.block(s.x.data(), nav::kStates);
  } else {
    s.x_post = s.x = s.x_pred;
    s.p_post = s.p_pred;
  }
  if (!r.done()) throw std::invalid_argument("smoother step blob too long");
}

void RowInserter::insert(const SmootherStepRow& r) {
  const nav::SmootherStep& s = r.step;
  if (r.time) {
    step_.bind_int(1, to_us(*r.time));
  } else {
    step_.bind_null(1);
  }
  step_.bind_int(2, s.sequence)
      .bind_int(3, s.start ? 1 : 0)
      .bind_int(4, s.updated ? 1 : 0)
      .bind_real(5, s.t_start_s)
      .bind_real(6, s.t_s)
      .bind_real(7, s.solution.lat_rad)
      .bind_real(8, s.solution.lon_rad)
      .bind_real(9, s.solution.height_m)
      .bind_real(10, s.solution.heading_rad)
      .bind_real(11, s.solution.speed_mps)
      .bind_text(12, gyro_mode_name(s.solution.mode))
      .bind_text(13, r.status)
      .bind_blob(14, encode_step(s))
      .run();
}

void RowInserter::insert_smoothed(const TrackRow& r) { bind_track(smoothed_, r); }

void RowInserter::insert(const TrackRow& r) { bind_track(track_, r); }

void RowInserter::bind_track(Statement& s, const TrackRow& r) {
  s.bind_int(1, to_us(r.time))
      .bind_real(2, r.lat_deg)
      .bind_real(3, r.lon_deg)
      .bind_real(4, r.height_m)
      .bind_real(5, r.heading_deg)
      .bind_real(6, r.speed_mps)
      .bind_real(7, r.vn_mps)
      .bind_real(8, r.ve_mps)
      .bind_real(9, r.sigma_north_m)
      .bind_real(10, r.sigma_east_m)
      .bind_real(11, r.sigma_height_m)
      .bind_real(12, r.sigma_heading_deg)
      .bind_text(13, r.gyro_mode)
      .bind_text(14, r.status)
      .run();
}

void RowInserter::insert(const SnapshotRow& r) {
  const nav::NavigatorState& s = r.state;
  const auto p = row_major(s.P);
  snapshot_.bind_int(1, to_us(r.time))
      .bind_text(2, r.vehicle_id)
      .bind_text(3, r.config_fingerprint)
      .bind_real(4, s.time_s)
      .bind_real(5, s.position.lat_rad)
      .bind_real(6, s.position.lon_rad)
      .bind_real(7, s.position.height_m)
      .bind_real(8, s.heading_adjustment_rad)
      .bind_real(9, s.metres_per_pulse)
      .bind_text(10, gyro_mode_name(s.mode))
      .bind_real(11, s.height_msl_m)
      .bind_int(12, s.heading_initialised ? 1 : 0)
      .bind_blob(13, encode_doubles(std::span<const double>(s.x.data(), nav::kStates)))
      .bind_blob(14, encode_doubles(p))
      .run();
  const std::int64_t id = db_.last_insert_rowid();
  for (const CalibrationRow& c : r.calibration) {
    snapshot_calibration_.bind_int(1, id)
        .bind_text(2, name(c.kind))
        .bind_blob(3, encode_doubles(c.values))
        .bind_int(4, to_us(c.obtained))
        .bind_text(5, c.method)
        .run();
  }
}

void RowInserter::insert(const FixRow& r) {
  fix_.bind_int(1, to_us(r.time))
      .bind_text(2, name(r.source))
      .bind_real(3, r.lat_deg)
      .bind_real(4, r.lon_deg)
      .bind_real(5, r.sigma_m)
      .bind_real(6, r.innovation_north_m)
      .bind_real(7, r.innovation_east_m)
      .bind_real(8, r.test_ratio)
      .bind_int(9, r.accepted ? 1 : 0)
      .bind_text(10, r.reason)
      .run();
}

void RowInserter::insert(const EventRow& r) {
  event_.bind_int(1, to_us(r.time)).bind_text(2, name(r.kind)).bind_text(3, r.detail).run();
}

void RowInserter::insert(const CalibrationRow& r) {
  calibration_.bind_text(1, name(r.kind))
      .bind_blob(2, encode_doubles(r.values))
      .bind_int(3, to_us(r.obtained))
      .bind_text(4, r.method)
      .run();
}

// ---------------------------------------------------------------------------------------------------

TrackRow read_track(const Statement& s) {
  TrackRow r;
  r.time = from_us(s.column_int(0));
  r.lat_deg = s.column_real(1);
  r.lon_deg = s.column_real(2);
  r.height_m = s.column_real(3);
  r.heading_deg = s.column_real(4);
  r.speed_mps = s.column_real(5);
  r.vn_mps = s.column_real(6);
  r.ve_mps = s.column_real(7);
  r.sigma_north_m = s.column_real(8);
  r.sigma_east_m = s.column_real(9);
  r.sigma_height_m = s.column_real(10);
  r.sigma_heading_deg = s.column_real(11);
  r.gyro_mode = s.column_text(12);
  r.status = s.column_text(13);
  return r;
}

SnapshotRow read_snapshot(Database& db, const Statement& s) {
  constexpr std::string_view table = "snapshots";
  SnapshotRow r;
  const std::int64_t id = s.column_int(0);
  r.time = from_us(s.column_int(1));
  r.vehicle_id = s.column_text(2);
  r.config_fingerprint = s.column_text(3);
  nav::NavigatorState& st = r.state;
  st.time_s = s.column_real(4);
  st.position.lat_rad = s.column_real(5);
  st.position.lon_rad = s.column_real(6);
  st.position.height_m = s.column_real(7);
  st.heading_adjustment_rad = s.column_real(8);
  st.metres_per_pulse = s.column_real(9);
  const std::string mode = s.column_text(10);
  const auto parsed = parse_gyro_mode(mode);
  if (!parsed) bad(s, table, "unknown gyro_mode '" + mode + "' (snapshot id " + std::to_string(id) + ")");
  st.mode = *parsed;
  st.height_msl_m = s.column_real(11);
  st.heading_initialised = s.column_int(12) != 0;
  const auto x = doubles(s, 13, nav::kStates, table, "x");
  for (int i = 0; i < nav::kStates; ++i) st.x(i) = x[static_cast<std::size_t>(i)];
  const auto p = doubles(s, 14, nav::kStates * nav::kStates, table, "p");
  for (int i = 0; i < nav::kStates; ++i) {
    for (int j = 0; j < nav::kStates; ++j) st.P(i, j) = p[static_cast<std::size_t>(i * nav::kStates + j)];
  }
  Statement cal(db, "SELECT " + std::string(kCalibrationColumns) +
                        " FROM snapshot_calibration WHERE snapshot_id = ?1 ORDER BY rowid");
  cal.bind_int(1, id);
  while (cal.step()) r.calibration.push_back(read_calibration(cal));
  return r;
}

FixRow read_fix(const Statement& s) {
  FixRow r;
  r.time = from_us(s.column_int(0));
  const std::string source = s.column_text(1);
  const auto parsed = parse_fix_source(source);
  if (!parsed) bad(s, "fixes", "unknown source '" + source + "'");
  r.source = *parsed;
  r.lat_deg = s.column_real(2);
  r.lon_deg = s.column_real(3);
  r.sigma_m = s.column_real(4);
  r.innovation_north_m = s.column_real(5);
  r.innovation_east_m = s.column_real(6);
  r.test_ratio = s.column_real(7);
  r.accepted = s.column_int(8) != 0;
  r.reason = s.column_text(9);
  return r;
}

EventRow read_event(const Statement& s) {
  EventRow r;
  r.time = from_us(s.column_int(0));
  const std::string kind = s.column_text(1);
  const auto parsed = parse_event_kind(kind);
  if (!parsed) bad(s, "events", "unknown kind '" + kind + "'");
  r.kind = *parsed;
  r.detail = s.column_text(2);
  return r;
}

SmootherStepRow read_smoother_step(const Statement& s) {
  constexpr std::string_view table = "smoother_steps";
  SmootherStepRow r;
  if (!s.column_is_null(0)) r.time = from_us(s.column_int(0));
  nav::SmootherStep& st = r.step;
  st.sequence = s.column_int(1);
  st.start = s.column_int(2) != 0;
  st.updated = s.column_int(3) != 0;
  st.t_start_s = s.column_real(4);
  st.t_s = s.column_real(5);
  st.solution.lat_rad = s.column_real(6);
  st.solution.lon_rad = s.column_real(7);
  st.solution.height_m = s.column_real(8);
  st.solution.heading_rad = s.column_real(9);
  st.solution.speed_mps = s.column_real(10);
  const std::string mode = s.column_text(11);
  const auto parsed = parse_gyro_mode(mode);
  if (!parsed) bad(s, table, "unknown gyro_mode '" + mode + "'");
  st.solution.mode = *parsed;
  r.status = s.column_text(12);
  try {
    decode_step(s.column_blob(13), st);
  } catch (const std::invalid_argument& e) {
    bad(s, table, e.what());
  }
  return r;
}

CalibrationRow read_calibration(const Statement& s, int first) {
  CalibrationRow r;
  const std::string kind = s.column_text(first);
  const auto parsed = parse_calibration_kind(kind);
  if (!parsed) bad(s, "calibration", "unknown kind '" + kind + "'");
  r.kind = *parsed;
  r.values = doubles(s, first + 1, value_count(r.kind), "calibration", "coefficients");
  r.obtained = from_us(s.column_int(first + 2));
  r.method = s.column_text(first + 3);
  return r;
}

}  // namespace plans::storage
