#include "experiments/runner/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tests/experiments/runner/sync.h"

namespace ltldmp::experiments::runner {
namespace {

using test::Barrier;
using test::Event;

TEST(ParallelFor, CallsEveryItemExactlyOnce) {
  for (const int threads : {1, 2, 7, 64}) {
    std::vector<std::atomic<int>> calls(100);
    ParallelFor(calls.size(), threads, [&](size_t i) { ++calls[i]; });
    for (size_t i = 0; i < calls.size(); ++i) EXPECT_EQ(calls[i].load(), 1) << i << " " << threads;
  }
  ParallelFor(0, 4, [](size_t) { FAIL() << "no items"; });
}

// Each round of `threads` items meets at a barrier, which only `threads` items running at the
// same time can pass; a count of the items inside shows that no more than that ever run.
TEST(ParallelFor, RunsAsManyItemsAtOnceAsItHasThreadsAndNoMore) {
  for (const int threads : {2, 3, 4}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    Barrier barrier(threads);
    std::atomic<int> inside{0};
    std::mutex mutex;
    std::set<std::thread::id> workers;
    ParallelFor(3 * threads, threads, [&](size_t i) {
      const int now = ++inside;
      EXPECT_LE(now, threads) << "item " << i << " started while " << now - 1 << " ran";
      {
        std::lock_guard<std::mutex> lock(mutex);
        workers.insert(std::this_thread::get_id());
      }
      EXPECT_TRUE(barrier.ArriveAndWait())
          << "item " << i << ": fewer than " << threads << " items ran at the same time";
      --inside;
    });
    EXPECT_EQ(workers.size(), static_cast<size_t>(threads));
  }
}

TEST(ParallelFor, FewerItemsThanThreadsAllRunAtOnce) {
  Barrier barrier(3);
  ParallelFor(3, 8, [&](size_t i) {
    EXPECT_TRUE(barrier.ArriveAndWait()) << "item " << i << ": the 3 items did not run together";
  });
}

// One thread: the items run one after the other on the calling thread, in order.
TEST(ParallelFor, OneThreadRunsTheItemsInOrderOnTheCallingThread) {
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<int> inside{0};
  std::vector<size_t> order;
  ParallelFor(20, 1, [&](size_t i) {
    EXPECT_EQ(++inside, 1) << "item " << i << " overlaps another";
    EXPECT_EQ(std::this_thread::get_id(), caller) << "item " << i;
    order.push_back(i);
    --inside;
  });
  std::vector<size_t> expected(20);
  for (size_t i = 0; i < expected.size(); ++i) expected[i] = i;
  EXPECT_EQ(order, expected);
}

// Sets an event when the thread that first used it ends.
struct OnThreadEnd {
  Event* event = nullptr;
  ~OnThreadEnd() {
    if (event != nullptr) event->Set();
  }
};

// Two threads. Item 3 throws only once item 4 has started (so item 4 runs on the other thread),
// and item 4 returns only once the thread of item 3 has ended, which it does only after
// ParallelFor has seen the error. The thread of item 4 must then start nothing more: exactly
// items 0 to 4 started, whatever the scheduling.
TEST(ParallelFor, StartsNoItemAfterAnItemThrowsAndRethrowsTheError) {
  Event item_4_started, thrower_ended;
  std::atomic<int> started{0};
  try {
    ParallelFor(200, 2, [&](size_t i) {
      ++started;
      if (i == 3) {
        thread_local OnThreadEnd on_end;
        on_end.event = &thrower_ended;
        EXPECT_TRUE(item_4_started.WaitFor()) << "item 4 did not start while item 3 ran";
        throw std::runtime_error("disk full");
      }
      if (i == 4) {
        item_4_started.Set();
        EXPECT_TRUE(thrower_ended.WaitFor())
            << "the thread whose item threw did not end: it went on taking items";
      }
    });
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "disk full");
  }
  EXPECT_EQ(started.load(), 5);
}

// Of two errors the first is rethrown: item 0 throws only once the thread of item 1, which threw,
// has ended, so ParallelFor has recorded item 1's error by then.
TEST(ParallelFor, RethrowsTheErrorThatCameFirst) {
  Event item_1_ended;
  try {
    ParallelFor(2, 2, [&](size_t i) {
      if (i == 1) {
        thread_local OnThreadEnd on_end;
        on_end.event = &item_1_ended;
        throw std::runtime_error("item 1");
      }
      EXPECT_TRUE(item_1_ended.WaitFor()) << "the thread of item 1 did not end while item 0 ran";
      throw std::runtime_error("item 0");
    });
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "item 1");
  }
}

}  // namespace
}  // namespace ltldmp::experiments::runner
