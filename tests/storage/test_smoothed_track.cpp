#include "storage/smoothed_track.hpp"

#include <gtest/gtest.h>

#include "storage/reader.hpp"
#include "storage/row_io.hpp"
#include "storage/schema.hpp"
#include "tests/storage/fixtures.hpp"

namespace plans::storage {
namespace {

using test::TempDir;
using test::utc_s;

std::vector<TrackRow> rows(int first, int n, double lat_offset) {
  std::vector<TrackRow> out;
  for (int i = first; i < first + n; ++i) {
    TrackRow r = test::track_row(i, utc_s(i));
    r.lat_deg += lat_offset;
    out.push_back(r);
  }
  return out;
}

TEST(SmoothedTrack, ReplacesTheRowsOfItsTimeSpanAndKeepsTheOthersAndTheFiltersTrack) {
  TempDir dir;
  const auto path = dir / "plans.db";
  {
    OpenResult r = open_or_create(path);
    RowInserter in(r.db);
    for (const auto& t : rows(0, 10, 0)) in.insert(t);  // the filter's track
  }
  EXPECT_EQ(replace_smoothed_track(path, rows(0, 10, 0.5)), 0);
  EXPECT_EQ(replace_smoothed_track(path, rows(4, 3, 0.25)), 3);  // seconds 4..6 smoothed again
  const Reader reader(path);
  const auto smoothed = reader.query_track(std::nullopt, std::nullopt, 100, true).rows;
  ASSERT_EQ(smoothed.size(), 10u);
  for (int i = 0; i < 10; ++i) {
    const double offset = i >= 4 && i <= 6 ? 0.25 : 0.5;
    EXPECT_DOUBLE_EQ(smoothed[static_cast<std::size_t>(i)].lat_deg, test::track_row(i, utc_s(i)).lat_deg + offset);
  }
  EXPECT_EQ(reader.query_track(std::nullopt, std::nullopt, 100).rows, rows(0, 10, 0));
  EXPECT_EQ(replace_smoothed_track(path, {}), 0);
}

TEST(SmoothedTrack, AnOlderDatabaseIsMigratedAndAMissingDirectoryIsAnError) {
  TempDir dir;
  {
    Database db = Database::open(dir / "v2.db", OpenMode::read_write_create);
    migrate(db, 2);
  }
  EXPECT_EQ(replace_smoothed_track(dir / "v2.db", rows(0, 2, 0)), 0);
  EXPECT_EQ(Reader(dir / "v2.db").query_track(std::nullopt, std::nullopt, 10, true).rows.size(), 2u);
  EXPECT_THROW(replace_smoothed_track(dir / "no" / "such" / "dir.db", rows(0, 1, 0)), StorageError);
}

}  // namespace
}  // namespace plans::storage
