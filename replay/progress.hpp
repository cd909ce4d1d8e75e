#pragma once
// A run's progress line: simulated time, phase, rotations, steps per second and the time
// left, at most every `interval_s` (every 0.5 s, on one line rewritten, on a terminal).

#include <chrono>
#include <cstdint>
#include <ostream>
#include <string>

#include "state.hpp"

namespace shearcell {

// "hh:mm:ss", or "--:--:--" for a time not known.
std::string clock_text(double s);

class Progress {
 public:
  Progress(std::ostream* out, bool terminal, double interval_s, std::uint64_t end_step, double dt_s,
           std::uint64_t step0);

  void maybe_report(const State& s, const std::string& phase);
  void finish();  // ends the rewritten line on a terminal
  double elapsed_s() const;

 private:
  using clock = std::chrono::steady_clock;
  std::ostream* out_;
  bool tty_;
  double interval_s_;
  std::uint64_t end_step_;
  double dt_s_;
  clock::time_point start_, last_;
  std::uint64_t last_step_;
};

}  // namespace shearcell
