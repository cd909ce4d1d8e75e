#pragma once
// How the threads of the fast step split the free disks (each thread gathers, kicks and
// drifts its range and computes their pairs; the last thread also moves the walls),
// rebalanced from the threads' measured busy times, as LAMMPS's `balance` does with its
// domains. Which thread computes a disk or a pair never changes a bit (each one's
// arithmetic is the same wherever it runs, and no sum crosses threads), so the split may
// follow the clock.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace shearcell {

class ThreadShares {
 public:
  // Even shares for `threads` threads; nothing changes when already sized so.
  void resize(std::size_t threads) {
    if (threads == threads_) return;
    threads_ = threads;
    cut_.resize(threads + 1);
    for (std::size_t t = 0; t <= threads; ++t)
      cut_[t] = static_cast<double>(t) / static_cast<double>(threads);
    busy_.assign(threads * kStride, 0.0);
  }
  // The fraction of the disks before thread t's: 0 for t = 0, 1 for t = threads.
  double cut(std::size_t t) const { return cut_[t]; }
  // Thread t spent `us` on its part (each thread writes its own cache line).
  void add_busy(std::size_t t, double us) { busy_[t * kStride] += us; }

  // Each share moves halfway to what would have let every thread finish together at the
  // rates measured since the last call, unless no cut would move by kDeadBand (a move
  // splits the pairs again, pair_split.hpp); the times start again from 0. When a thread
  // recorded no time the shares stay.
  void rebalance() {
    std::vector<double> rate(threads_);
    double total = 0.0;
    bool timed = true;
    for (std::size_t t = 0; t < threads_; ++t) {
      const double busy = busy_[t * kStride];
      timed = timed && busy > 0.0;
      rate[t] = busy > 0.0 ? (cut_[t + 1] - cut_[t]) / busy : 0.0;
      total += rate[t];
      busy_[t * kStride] = 0.0;
    }
    if (!timed || !(total > 0.0)) return;
    const double floor = 0.1 / static_cast<double>(threads_);
    std::vector<double> share(threads_);
    double sum = 0.0;
    for (std::size_t t = 0; t < threads_; ++t) {
      share[t] = std::max(floor, 0.5 * (cut_[t + 1] - cut_[t]) + 0.5 * rate[t] / total);
      sum += share[t];
    }
    std::vector<double> cut(threads_ + 1, 0.0);
    double moved = 0.0;
    for (std::size_t t = 0; t < threads_; ++t) {
      cut[t + 1] = t + 1 == threads_ ? 1.0 : cut[t] + share[t] / sum;
      moved = std::max(moved, std::abs(cut[t + 1] - cut_[t + 1]));
    }
    if (moved >= kDeadBand) cut_ = cut;
  }

  // The least move of a cut that rebalance() makes, as a fraction of the disks.
  static constexpr double kDeadBand = 0.01;

 private:
  static constexpr std::size_t kStride = 8;  // doubles: one cache line per thread
  std::size_t threads_ = 0;
  std::vector<double> cut_;
  std::vector<double> busy_;
};

}  // namespace shearcell
