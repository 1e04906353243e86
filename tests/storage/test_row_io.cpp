#include "storage/row_io.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "storage/schema.hpp"
#include "tests/storage/fixtures.hpp"

namespace plans::storage {
namespace {

using test::TempDir;

class RowIo : public ::testing::Test {
 protected:
  TempDir dir;
  Database db = open_or_create(dir / "plans.db").db;
};

TEST_F(RowIo, TrackRoundTrip) {
  TrackRow r = test::track_row(42, test::utc_s(12.345678));
  r.sigma_heading_deg = std::numeric_limits<double>::quiet_NaN();  // unknown: stored NULL, read NaN
  RowInserter(db).insert(r);
  Statement s(db, "SELECT " + std::string(kTrackColumns) + " FROM track");
  ASSERT_TRUE(s.step());
  TrackRow back = read_track(s);
  EXPECT_TRUE(std::isnan(back.sigma_heading_deg));
  back.sigma_heading_deg = r.sigma_heading_deg = 0;
  EXPECT_EQ(back, r);
}

TEST_F(RowIo, SmootherStepRoundTripIsBitExactWithAndWithoutUpdatesAndUtc) {
  RowInserter in(db);
  const std::vector<SmootherStepRow> rows{test::smoother_step_row(test::utc_s(5.25), 7, true, 0.5),
                                          test::smoother_step_row(std::nullopt, 8, false, 0.75)};
  for (const auto& r : rows) in.insert(r);
  Statement s(db, "SELECT " + std::string(kSmootherStepColumns) + " FROM smoother_steps ORDER BY id");
  for (const auto& r : rows) {
    ASSERT_TRUE(s.step());
    const SmootherStepRow back = read_smoother_step(s);
    EXPECT_EQ(back, r);
    EXPECT_EQ(std::memcmp(back.step.p_post.data(), r.step.p_post.data(), sizeof(double) * 64), 0);
  }
  EXPECT_FALSE(s.step());
  // Without updates the blob holds Φ, x⁻ and P⁻ only; zeros take no room.
  const auto updated = db.query_int("SELECT length(data) FROM smoother_steps WHERE sequence = 7");
  const auto plain = db.query_int("SELECT length(data) FROM smoother_steps WHERE sequence = 8");
  EXPECT_LT(plain, updated);
  EXPECT_LT(updated, (64 + 8 + 36 + 8 + 36 + 8) * 8);
}

TEST(StepBlob, NonZerosByMaskAndAMalformedBlobIsRefused) {
  nav::SmootherStep s;
  s.phi = nav::StateMatrix::Identity();
  s.p_pred(2, 2) = 4.0;
  s.x_pred(7) = -0.0;  // a negative zero is kept
  const auto blob = encode_step(s);
  EXPECT_EQ(blob.size(), 8 + 8 * 8 + 8 + 8 + 8 + 8u);  // Φ: mask + 8 ones; x⁻: mask + 1; P⁻: mask + 1
  nav::SmootherStep back;
  decode_step(blob, back);
  EXPECT_EQ(back.phi, s.phi);
  EXPECT_TRUE(std::signbit(back.x_pred(7)));
  EXPECT_EQ(back.p_pred, s.p_pred);
  EXPECT_EQ(back.p_post, s.p_pred);  // not updated: the posterior is the prior
  auto shorter = blob;
  shorter.pop_back();
  EXPECT_THROW(decode_step(shorter, back), std::invalid_argument);
  auto longer = blob;
  longer.resize(blob.size() + 8);
  EXPECT_THROW(decode_step(longer, back), std::invalid_argument);
}

TEST_F(RowIo, SnapshotRoundTripIsBitExact) {
  const SnapshotRow r = test::snapshot_row(test::utc_s(99.5), 0.25);
  RowInserter(db).insert(r);
  Statement s(db, "SELECT " + std::string(kSnapshotColumns) + " FROM snapshots");
  ASSERT_TRUE(s.step());
  const SnapshotRow back = read_snapshot(db, s);
  EXPECT_EQ(back, r);
  EXPECT_EQ(std::memcmp(back.state.x.data(), r.state.x.data(), sizeof(double) * 8), 0);
  EXPECT_EQ(std::memcmp(back.state.P.data(), r.state.P.data(), sizeof(double) * 64), 0);
  // P is stored row-major (the API's order): the blob's second double is P(0, 1).
  const auto blob = db.query_text("SELECT hex(substr(p, 9, 8)) FROM snapshots");
  const auto expect = encode_doubles(std::vector<double>{r.state.P(0, 1)});
  char hex[17];
  for (int i = 0; i < 8; ++i) {
    std::snprintf(hex + 2 * i, 3, "%02X", std::to_integer<unsigned>(expect[static_cast<std::size_t>(i)]));
  }
  EXPECT_EQ(blob, std::string(hex, 16));
  EXPECT_EQ(back.calibration.size(), 2u);
  EXPECT_EQ(back.calibration[0].kind, CalibrationKind::odometer_scale);  // in the order given
}

TEST_F(RowIo, FixEventAndCalibrationRoundTrips) {
  RowInserter in(db);
  const FixRow fix{test::utc_s(5), FixSource::transit, 78.25, 15.5, 55.0, -12.5, 3.25, 0.4, false,
                   "gate: test ratio 31.2 > 25"};
  const EventRow event{test::utc_s(6), EventKind::mode_change, "gyrocompass -> directional (latitude 80.2 N)"};
  const CalibrationRow cal{CalibrationKind::magnetic, {0.1, 0.2, 0.3, 0.4, 0.5, -0.6}, test::utc_s(7),
                           "calibration circle"};
  in.insert(fix);
  in.insert(event);
  in.insert(cal);
  Statement f(db, "SELECT " + std::string(kFixColumns) + " FROM fixes");
  ASSERT_TRUE(f.step());
  EXPECT_EQ(read_fix(f), fix);
  Statement e(db, "SELECT " + std::string(kEventColumns) + " FROM events");
  ASSERT_TRUE(e.step());
  EXPECT_EQ(read_event(e), event);
  Statement c(db, "SELECT " + std::string(kCalibrationColumns) + " FROM calibration");
  ASSERT_TRUE(c.step());
  EXPECT_EQ(read_calibration(c), cal);
}

TEST_F(RowIo, RowsEditedByHandAreRefusedWithTheTableAndValue) {
  db.exec("INSERT INTO events (time_us, kind, detail) VALUES (0, 'alien_landing', '')");
  Statement e(db, "SELECT " + std::string(kEventColumns) + " FROM events");
  ASSERT_TRUE(e.step());
  try {
    read_event(e);
    FAIL();
  } catch (const StorageError& err) {
    EXPECT_NE(std::string(err.what()).find("events row: unknown kind 'alien_landing'"), std::string::npos)
        << err.what();
  }
  db.exec("INSERT INTO calibration (kind, coefficients, obtained_us, method) VALUES ('magnetic', x'00', 0, '')");
  Statement c(db, "SELECT " + std::string(kCalibrationColumns) + " FROM calibration");
  ASSERT_TRUE(c.step());
  EXPECT_THROW(read_calibration(c), StorageError);
}

}  // namespace
}  // namespace plans::storage
