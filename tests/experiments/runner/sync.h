#pragma once
// Events for the runner's concurrency tests: threads meet at a Barrier or wait for an Event
// instead of sleeping, so what a test asserts follows from the order of events and not from how
// fast the machine happens to schedule threads. Every wait is bounded by a hang guard, so a
// runner that never lets the awaited event happen fails the test with a message instead of
// hanging it. Needs only the standard library.

#include <chrono>
#include <condition_variable>
#include <mutex>

namespace ltldmp::experiments::runner::test {

// How long a wait may take before a test calls it a hang. The awaited events are a few thread
// switches apart, so this is far above any delay of a loaded machine or a sanitizer build,
// and far below ctest's own timeout.
inline constexpr std::chrono::milliseconds kHangGuard{30000};

// A flag that one thread sets and others wait for; once set it stays set.
class Event {
 public:
  void Set() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      set_ = true;
    }
    changed_.notify_all();
  }

  // Whether the event was set, waiting up to `limit` for it.
  bool WaitFor(std::chrono::milliseconds limit = kHangGuard) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, limit, [this] { return set_; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  bool set_ = false;
};

// `count` threads arrive; each waits until all `count` have arrived, then all go on together.
// Reusable: the next `count` arrivals form the next round. A wait that runs out breaks the
// barrier: every thread waiting then and every later arrival returns false at once, so one
// missing thread fails a test once instead of stalling each round.
class Barrier {
 public:
  explicit Barrier(int count) : count_(count) {}

  // True when all `count` threads of this round arrived within `limit` of this one.
  bool ArriveAndWait(std::chrono::milliseconds limit = kHangGuard) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (broken_) return false;
    const long round = round_;
    if (++arrived_ == count_) {
      arrived_ = 0;
      ++round_;
      changed_.notify_all();
      return true;
    }
    if (changed_.wait_for(lock, limit, [&] { return round_ != round || broken_; }) &&
        round_ != round) {
      return true;
    }
    broken_ = true;
    changed_.notify_all();
    return false;
  }

 private:
  const int count_;
  std::mutex mutex_;
  std::condition_variable changed_;
  int arrived_ = 0;
  long round_ = 0;
  bool broken_ = false;
};

}  // namespace ltldmp::experiments::runner::test
