#include "histogram.hpp"

#include <cmath>

namespace shearcell {

namespace {
bool bin_of(double lo, double hi, std::size_t n, double v, std::size_t& k) {
  if (!(v >= lo && v < hi)) return false;
  k = static_cast<std::size_t>((v - lo) / (hi - lo) * static_cast<double>(n));
  if (k >= n) k = n - 1;
  return true;
}
}  // namespace

void Histogram::add(double v) {
  total += 1.0;
  std::size_t k = 0;
  if (bin_of(lo, hi, counts.size(), v, k))
    counts[k] += 1.0;
  else
    outside += 1.0;
}

double Histogram::density(std::size_t k) const {
  return total > 0 ? counts[k] / (total * width()) : 0.0;
}

void Histogram2D::add(double vx, double vy) {
  total += 1.0;
  std::size_t i = 0, j = 0;
  if (bin_of(x.lo, x.hi, x.counts.size(), vx, i) && bin_of(y.lo, y.hi, y.counts.size(), vy, j))
    counts[i * y.counts.size() + j] += 1.0;
}

double Histogram2D::density(std::size_t ix, std::size_t iy) const {
  return total > 0 ? counts[ix * y.counts.size() + iy] / (total * x.width() * y.width()) : 0.0;
}

}  // namespace shearcell
