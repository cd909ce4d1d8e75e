#pragma once
// A barrier for the threads of the step's parallel region, where they meet at each step.
// Each thread publishes how many barriers it has reached on a cache line of its own and
// waits until every other thread has reached as many: a fraction of an OpenMP barrier's
// cost (tools/bench/README.md).
//
// It carries no data: the counters only order the threads' plain writes before it
// (release) against their reads after it (acquire), as any barrier does, so it cannot
// change a bit of the state. A thread that waits long yields the processor, and one of
// more threads than processors yields at once, so that every thread makes progress.

#include <omp.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <thread>

#include "cpu_features.hpp"

namespace shearcell {

class SpinBarrier {
 public:
  SpinBarrier() = default;
  // A copy is a new barrier, for no threads yet (reset() it before use).
  SpinBarrier(const SpinBarrier&) {}
  SpinBarrier& operator=(const SpinBarrier&) {
    threads_ = 0;
    reached_.reset();
    return *this;
  }

  // For `threads` threads, none of which has reached a barrier yet. Call from one thread,
  // before the others use it.
  void reset(std::size_t threads) {
    threads_ = threads;
    reached_ = std::make_unique<Counter[]>(threads);
    // More threads than processors: a thread waits for one that is not running, so it
    // gives its processor up at once.
    spins_before_yield_ =
        threads > static_cast<std::size_t>(omp_get_num_procs()) ? 0 : kSpinsBeforeYield;
  }

  // Thread `tid`'s arrival; returns when every thread has arrived as often.
  void wait(std::size_t tid) {
    arrive(tid);
    wait_for_others(tid);
  }

  // The same in two halves, as C++20's std::barrier's arrive and wait: what thread `tid`
  // wrote before arrive() is seen by every thread once its wait_for_others() has returned;
  // in between, the thread may work on what no other thread reads before the barrier.
  void arrive(std::size_t tid) {
    reached_[tid].n.store(reached_[tid].n.load(std::memory_order_relaxed) + 1,
                          std::memory_order_release);
  }
  // Returns when every thread has arrived as often as thread `tid`.
  void wait_for_others(std::size_t tid) {
    const std::uint64_t mine = reached_[tid].n.load(std::memory_order_relaxed);
    for (std::size_t t = 0; t < threads_; ++t) {
      if (t == tid) continue;
      for (std::uint32_t spins = 0; reached_[t].n.load(std::memory_order_acquire) < mine;)
        if (++spins < spins_before_yield_)
          spin_pause();
        else
          std::this_thread::yield();
    }
  }

 private:
  // About 20-40 µs of pauses: far longer than the threads of a step wait for each other
  // when each has a processor.
  static constexpr std::uint32_t kSpinsBeforeYield = 2048;
  std::uint32_t spins_before_yield_ = kSpinsBeforeYield;
  struct alignas(64) Counter {
    std::atomic<std::uint64_t> n{0};
  };
  std::size_t threads_ = 0;
  std::unique_ptr<Counter[]> reached_;
};

}  // namespace shearcell
