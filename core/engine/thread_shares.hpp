#pragma once
// How the threads of the fast step split its two kinds of work, the free disks (gather,
// kick and drift; the last thread also moves the walls) and the listed pairs, rebalanced
// from the threads' measured busy times, as LAMMPS's `balance` does with its domains.
// Which thread computes a disk or a pair never changes a bit (each one's arithmetic is the
// same wherever it runs, and no sum crosses threads), so the split may follow the clock.

#include <algorithm>
#include <cstddef>
#include <vector>

namespace shearcell {

class ThreadShares {
 public:
  enum Work : std::size_t { disks = 0, pairs = 1 };

  // Even shares for `threads` threads; nothing changes when already sized so.
  void resize(std::size_t threads) {
    if (threads == threads_) return;
    threads_ = threads;
    for (auto& c : cut_) {
      c.resize(threads + 1);
      for (std::size_t t = 0; t <= threads; ++t)
        c[t] = static_cast<double>(t) / static_cast<double>(threads);
    }
    for (auto& b : busy_) b.assign(threads * kStride, 0.0);
  }
  // The fraction of work w before thread t's part: 0 for t = 0, 1 for t = threads.
  double cut(Work w, std::size_t t) const { return cut_[w][t]; }
  // Thread t spent `us` on its part of w (each thread writes its own cache line).
  void add_busy(Work w, std::size_t t, double us) { busy_[w][t * kStride] += us; }

  // Each share moves halfway to what would have let every thread finish together at the
  // rates measured since the last call; the times start again from 0. A kind of work
  // with a thread that recorded no time keeps its shares.
  void rebalance() {
    for (std::size_t w = 0; w < 2; ++w) {
      std::vector<double> rate(threads_);
      double total = 0.0;
      bool timed = true;
      for (std::size_t t = 0; t < threads_; ++t) {
        const double busy = busy_[w][t * kStride];
        timed = timed && busy > 0.0;
        rate[t] = busy > 0.0 ? (cut_[w][t + 1] - cut_[w][t]) / busy : 0.0;
        total += rate[t];
        busy_[w][t * kStride] = 0.0;
      }
      if (!timed || !(total > 0.0)) continue;
      const double floor = 0.1 / static_cast<double>(threads_);
      std::vector<double> share(threads_);
      double sum = 0.0;
      for (std::size_t t = 0; t < threads_; ++t) {
        share[t] = std::max(floor, 0.5 * (cut_[w][t + 1] - cut_[w][t]) + 0.5 * rate[t] / total);
        sum += share[t];
      }
      for (std::size_t t = 0; t < threads_; ++t) cut_[w][t + 1] = cut_[w][t] + share[t] / sum;
      cut_[w][threads_] = 1.0;
    }
  }

 private:
  static constexpr std::size_t kStride = 8;  // doubles: one cache line per thread
  std::size_t threads_ = 0;
  std::vector<double> cut_[2];
  std::vector<double> busy_[2];
};

}  // namespace shearcell
