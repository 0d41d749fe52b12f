#include "experiments/runner/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace ltldmp::experiments::runner {
namespace {

TEST(ParallelFor, CallsEveryItemExactlyOnce) {
  for (const int threads : {1, 2, 7, 64}) {
    std::vector<std::atomic<int>> calls(100);
    ParallelFor(calls.size(), threads, [&](size_t i) { ++calls[i]; });
    for (size_t i = 0; i < calls.size(); ++i) EXPECT_EQ(calls[i].load(), 1) << i << " " << threads;
  }
  ParallelFor(0, 4, [](size_t) { FAIL() << "no items"; });
}

TEST(ParallelFor, RunsItemsConcurrently) {
  std::atomic<int> running{0}, most{0};
  ParallelFor(8, 4, [&](size_t) {
    const int now = ++running;
    int seen = most.load();
    while (now > seen && !most.compare_exchange_weak(seen, now)) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    --running;
  });
  EXPECT_GT(most.load(), 1);
  EXPECT_LE(most.load(), 4);
}

TEST(ParallelFor, StopsAndRethrowsTheFirstError) {
  std::atomic<int> started{0};
  try {
    // The other items take 1 ms each, so without the stop the 200 would take 100 ms after the
    // throw at item 3.
    ParallelFor(200, 2, [&](size_t i) {
      ++started;
      if (i == 3) throw std::runtime_error("disk full");
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    });
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "disk full");
  }
  EXPECT_LT(started.load(), 200);
}

}  // namespace
}  // namespace ltldmp::experiments::runner
