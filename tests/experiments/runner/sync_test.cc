#include "tests/experiments/runner/sync.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

namespace ltldmp::experiments::runner::test {
namespace {

// A limit for waits that must run out: nothing can end them early.
constexpr std::chrono::milliseconds kShort{5};

TEST(Event, AWaitRunsOutUnlessTheEventIsSetAndThenAlwaysSucceeds) {
  Event event;
  EXPECT_FALSE(event.WaitFor(kShort)) << "nobody set it";
  std::thread setter([&] { event.Set(); });
  EXPECT_TRUE(event.WaitFor());
  setter.join();
  EXPECT_TRUE(event.WaitFor(kShort)) << "it stays set";
}

// Each thread counts its arrival in a round before the barrier and checks after it that all
// threads arrived in that round: no thread gets through early, in any round.
TEST(Barrier, LetsNoThreadThroughBeforeAllArriveRoundAfterRound) {
  constexpr int kThreads = 4, kRounds = 50;
  Barrier barrier(kThreads);
  std::vector<std::atomic<int>> arrived(kRounds);
  std::atomic<int> early{0}, broken{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&] {
      for (int round = 0; round < kRounds; ++round) {
        ++arrived[round];
        if (!barrier.ArriveAndWait()) ++broken;
        if (arrived[round].load() != kThreads) ++early;
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(early.load(), 0);
  EXPECT_EQ(broken.load(), 0);
}

TEST(Barrier, AMissingThreadBreaksItForEveryoneWaitingAndAfter) {
  Barrier barrier(3);
  std::atomic<bool> second{true};
  std::thread other([&] { second = barrier.ArriveAndWait(); });
  EXPECT_FALSE(barrier.ArriveAndWait(kShort)) << "the third thread never comes";
  other.join();
  EXPECT_FALSE(second.load()) << "the other waiting thread learns it too";
  EXPECT_FALSE(barrier.ArriveAndWait(kShort));
}

}  // namespace
}  // namespace ltldmp::experiments::runner::test
