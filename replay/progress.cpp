#include "progress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace shearcell {

std::string clock_text(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--:--";
  const auto t = static_cast<long long>(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02lld:%02lld:%02lld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

Progress::Progress(std::ostream* out, bool terminal, double interval_s, std::uint64_t end_step,
                   double dt_s, std::uint64_t step0)
    : out_(out),
      tty_(terminal),
      interval_s_(tty_ ? 0.5 : interval_s),
      end_step_(end_step),
      dt_s_(dt_s),
      start_(clock::now()),
      last_(start_),
      last_step_(step0) {}

void Progress::maybe_report(const State& s, const std::string& phase) {
  if (!out_) return;
  const auto now = clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < interval_s_) return;
  const double rate = static_cast<double>(s.step - last_step_) / since;
  last_ = now;
  last_step_ = s.step;
  const double left = static_cast<double>(end_step_ - std::min(end_step_, s.step)) / rate;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "t = %.3f s of %.3f s | %s | rotations %.3f | %.0f steps/s | left %s", s.time_s,
                static_cast<double>(end_step_) * dt_s_, phase.c_str(),
                s.walls.wheel_angle_rad / (2.0 * M_PI), rate, clock_text(left).c_str());
  if (tty_)
    *out_ << "\r" << buf << "\x1b[K" << std::flush;
  else
    *out_ << buf << "\n" << std::flush;
}

void Progress::finish() {
  if (out_ && tty_) *out_ << "\n";
}

double Progress::elapsed_s() const {
  return std::chrono::duration<double>(clock::now() - start_).count();
}

}  // namespace shearcell
