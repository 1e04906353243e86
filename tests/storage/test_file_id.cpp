#include "storage/file_id.hpp"

#include <gtest/gtest.h>

#include <cerrno>

#include "tests/storage/fixtures.hpp"

namespace plans::storage {
namespace {

namespace fs = std::filesystem;

TEST(FileId, TellsTheSameFileFromARecreatedOneAndAMissingOne) {
  test::TempDir dir;
  const auto path = dir / "plans.db";
  test::write_file(path, "a");
  const auto first = file_id(path);
  ASSERT_TRUE(first);
  EXPECT_EQ(file_id(path), first);
  fs::create_hard_link(path, dir / "link");
  EXPECT_EQ(file_id(dir / "link"), first);  // the same inode under another name
  test::write_file(dir / "other", "b");
  fs::rename(dir / "other", path);  // replaced: the name now points at another file
  const auto second = file_id(path);
  ASSERT_TRUE(second);
  EXPECT_NE(*second, *first);
  fs::remove(path);
  errno = 0;
  EXPECT_FALSE(file_id(path));
  EXPECT_EQ(errno, ENOENT);
}

}  // namespace
}  // namespace plans::storage
