// The bounded outgoing-line queue: FIFO, drop-oldest on overflow, counted, thread-safe.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <thread>
#include <vector>

#include "bridges/serial/write_queue.hpp"

namespace plans::serial {
namespace {

TEST(WriteQueue, IsFirstInFirstOut) {
  WriteQueue queue(4);
  EXPECT_EQ(queue.capacity(), 4U);
  EXPECT_FALSE(queue.pop().has_value());
  EXPECT_TRUE(queue.push("a"));
  EXPECT_TRUE(queue.push("b"));
  EXPECT_TRUE(queue.push("c"));
  EXPECT_EQ(queue.size(), 3U);
  EXPECT_EQ(queue.pop(), "a");
  EXPECT_EQ(queue.pop(), "b");
  EXPECT_EQ(queue.pop(), "c");
  EXPECT_FALSE(queue.pop().has_value());
  EXPECT_EQ(queue.drops(), 0U);
}

TEST(WriteQueue, OverflowDropsTheOldestAndCountsIt) {
  WriteQueue queue(2);
  EXPECT_TRUE(queue.push("1"));
  EXPECT_TRUE(queue.push("2"));
  EXPECT_FALSE(queue.push("3"));
  EXPECT_FALSE(queue.push("4"));
  EXPECT_EQ(queue.size(), 2U);
  EXPECT_EQ(queue.drops(), 2U);
  // The newest survive: stale aiding data is what goes.
  EXPECT_EQ(queue.pop(), "3");
  EXPECT_EQ(queue.pop(), "4");
  queue.count_drop();
  EXPECT_EQ(queue.drops(), 3U);
}

TEST(WriteQueue, ConcurrentProducersLoseNothingUncounted) {
  WriteQueue queue(16);
  constexpr int kThreads = 4;
  constexpr int kLines = 2000;
  std::set<std::string> popped;
  {
    std::vector<std::jthread> producers;
    for (int t = 0; t < kThreads; ++t) {
      producers.emplace_back([&queue, t] {
        for (int i = 0; i < kLines; ++i) queue.push(std::to_string(t) + ":" + std::to_string(i));
      });
    }
    // Consume while they produce, until every producer is done and the queue is empty.
    std::jthread consumer([&] {
      std::size_t idle_rounds = 0;
      while (popped.size() + queue.drops() < static_cast<std::size_t>(kThreads * kLines) &&
             idle_rounds < 10'000'000) {
        if (auto line = queue.pop()) {
          EXPECT_TRUE(popped.insert(*line).second) << "popped twice: " << *line;
        } else {
          ++idle_rounds;
        }
      }
    });
  }
  EXPECT_EQ(popped.size() + queue.drops(), static_cast<std::size_t>(kThreads * kLines));
  EXPECT_EQ(queue.size(), 0U);
}

}  // namespace
}  // namespace plans::serial
