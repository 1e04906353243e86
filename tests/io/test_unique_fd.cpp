// UniqueFd closes exactly what it owns, exactly once.
#include "bridges/io/unique_fd.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <utility>

namespace plans::io {
namespace {

bool is_open(int fd) { return ::fcntl(fd, F_GETFD) != -1; }

int open_null() { return ::open("/dev/null", O_RDONLY | O_CLOEXEC); }

TEST(UniqueFd, DefaultOwnsNothing) {
  const UniqueFd fd;
  EXPECT_EQ(fd.get(), -1);
  EXPECT_FALSE(fd.valid());
  EXPECT_FALSE(static_cast<bool>(fd));
  EXPECT_FALSE(UniqueFd(-1).valid());
}

TEST(UniqueFd, ClosesOnDestructionAndReset) {
  int raw = -1;
  {
    UniqueFd fd(open_null());
    raw = fd.get();
    ASSERT_TRUE(fd.valid());
    EXPECT_TRUE(static_cast<bool>(fd));
    EXPECT_TRUE(is_open(raw));
  }
  EXPECT_FALSE(is_open(raw));
  EXPECT_EQ(errno, EBADF);

  UniqueFd fd(open_null());
  raw = fd.get();
  fd.reset();
  EXPECT_FALSE(fd.valid());
  EXPECT_FALSE(is_open(raw));
}

TEST(UniqueFd, ResetToAnotherDescriptorClosesTheOldOneAndOwnsTheNew) {
  UniqueFd fd(open_null());
  const int old_raw = fd.get();
  const int new_raw = open_null();
  ASSERT_NE(new_raw, -1);
  fd.reset(new_raw);
  EXPECT_EQ(fd.get(), new_raw);
  EXPECT_FALSE(is_open(old_raw));
  EXPECT_TRUE(is_open(new_raw));
}

TEST(UniqueFd, MoveTransfersOwnershipAndReleaseGivesItUp) {
  UniqueFd a(open_null());
  const int raw = a.get();
  UniqueFd b(std::move(a));
  EXPECT_FALSE(a.valid());  // NOLINT(bugprone-use-after-move): the moved-from state is the point
  EXPECT_EQ(b.get(), raw);

  UniqueFd c;
  c = std::move(b);
  EXPECT_EQ(c.get(), raw);
  EXPECT_TRUE(is_open(raw));

  const int released = c.release();
  EXPECT_FALSE(c.valid());
  EXPECT_TRUE(is_open(released));  // not closed by c
  ::close(released);
}

TEST(UniqueFd, MoveAssignmentClosesTheOldDescriptor) {
  UniqueFd a(open_null());
  UniqueFd b(open_null());
  const int old_b = b.get();
  const int raw_a = a.get();
  b = std::move(a);
  EXPECT_EQ(b.get(), raw_a);
  EXPECT_FALSE(is_open(old_b));
}

TEST(UniqueFd, SelfMoveAssignmentKeepsTheDescriptorOpen) {
  UniqueFd a(open_null());
  const int raw = a.get();
  UniqueFd& same = a;
  a = std::move(same);
  EXPECT_EQ(a.get(), raw);
  EXPECT_TRUE(is_open(raw));
}

}  // namespace
}  // namespace plans::io
