#pragma once
// Histograms with fixed ranges, normalised to probability densities (values outside the
// range are counted in `outside` and left out of the density's normalisation: the
// density integrates to the fraction inside).

#include <cstddef>
#include <vector>

namespace shearcell {

struct Histogram {
  double lo = 0, hi = 1;
  std::vector<double> counts;
  double total = 0, outside = 0;
  Histogram(double lo_, double hi_, std::size_t bins) : lo(lo_), hi(hi_), counts(bins, 0.0) {}
  void add(double v);
  double width() const { return (hi - lo) / static_cast<double>(counts.size()); }
  double edge(std::size_t k) const { return lo + static_cast<double>(k) * width(); }
  double density(std::size_t k) const;  // counts / (total * width)
};

struct Histogram2D {
  Histogram x, y;              // ranges and bins of each axis (their own counts unused)
  std::vector<double> counts;  // [ix * ny + iy]
  double total = 0;
  Histogram2D(double xlo, double xhi, std::size_t nx, double ylo, double yhi, std::size_t ny)
      : x(xlo, xhi, nx), y(ylo, yhi, ny), counts(nx * ny, 0.0) {}
  void add(double vx, double vy);
  double density(std::size_t ix, std::size_t iy) const;
};

}  // namespace shearcell
