#include "contact_stress.hpp"

#include <algorithm>
#include <cmath>

#include "wall_reactions.hpp"

namespace shearcell {

double RadialBins::area(std::size_t k) const {
  const double a = edge(k), b = edge(k + 1);
  return std::acos(-1.0) * (b * b - a * a);
}

std::size_t RadialBins::of(double r) const {
  if (!(r >= r0_m) || !(width_m > 0.0) || !(r < edge(count))) return count;
  const auto k = static_cast<std::size_t>((r - r0_m) / width_m);
  return std::min(k, count - 1);
}

namespace {

void resize_all(FrameStress& s, std::size_t n) {
  for (auto* v : {&s.rr, &s.tt, &s.rt, &s.tr, &s.kin_rr, &s.kin_tt, &s.kin_rt, &s.torque,
                  &s.bottom_inside, &s.contacts, &s.free_disks})
    v->assign(n, 0.0);
}

// The parameters s in (0, 1) where the segment a + s b crosses a bin edge, sorted, with 0
// and 1 at the ends.
std::vector<double> edge_crossings(const RadialBins& bins, double ax, double ay, double bx,
                                   double by) {
  std::vector<double> s{0.0, 1.0};
  const double qa = bx * bx + by * by, qb = 2.0 * (ax * bx + ay * by), a2 = ax * ax + ay * ay;
  if (!(qa > 0.0)) return s;
  for (std::size_t k = 0; k <= bins.count; ++k) {
    const double e = bins.edge(k);
    const double disc = qb * qb - 4.0 * qa * (a2 - e * e);
    if (disc < 0.0) continue;
    const double root = std::sqrt(disc);
    for (const double t : {(-qb - root) / (2.0 * qa), (-qb + root) / (2.0 * qa)})
      if (t > 0.0 && t < 1.0) s.push_back(t);
  }
  std::sort(s.begin(), s.end());
  return s;
}

// The contact part of contact c, shared among the bins along its branch segment.
void add_contact(const RadialBins& bins, const Contact& c, const DiskView& d, FrameStress& out) {
  const double ax = d.px(c.j), ay = d.py(c.j);
  const double bx = d.px(c.i) - ax, by = d.py(c.i) - ay;  // branch j → i
  const std::vector<double> s = edge_crossings(bins, ax, ay, bx, by);
  for (std::size_t q = 0; q + 1 < s.size(); ++q) {
    const double part = s[q + 1] - s[q];
    if (!(part > 0.0)) continue;
    const double mid = 0.5 * (s[q] + s[q + 1]);
    const double px = ax + mid * bx, py = ay + mid * by, r = std::hypot(px, py);
    const std::size_t k = bins.of(r);
    if (k >= bins.count || !(r > 0.0)) continue;
    const double ux = px / r, uy = py / r;  // r̂; θ̂ = (−uy, ux)
    const double f_r = c.f.fx * ux + c.f.fy * uy, f_t = -c.f.fx * uy + c.f.fy * ux;
    const double b_r = bx * ux + by * uy, b_t = -bx * uy + by * ux;
    const double w = part / bins.area(k);
    out.rr[k] += w * f_r * b_r;
    out.tt[k] += w * f_t * b_t;
    out.rt[k] += w * f_t * b_r;
    out.tr[k] += w * f_r * b_t;
  }
}

// Contact c's moment across each circle between two bins that it has one centre on each
// side of.
void add_cut(const RadialBins& bins, const Contact& c, const DiskView& d, FrameStress& out) {
  const double ri = std::hypot(d.px(c.i), d.py(c.i)), rj = std::hypot(d.px(c.j), d.py(c.j));
  const double moment = c.cx * c.f.fy - c.cy * c.f.fx;  // c × f on i
  for (std::size_t k = 0; k + 1 < bins.count; ++k) {
    const double rho = bins.edge(k + 1);
    if (ri > rho && rj <= rho) out.torque[k] += moment;        // i outside: f on the outside
    else if (rj > rho && ri <= rho) out.torque[k] -= moment;  // j outside takes −f
  }
}

}  // namespace

FrameStress frame_stress(const RadialBins& bins, const std::vector<Contact>& contacts,
                         const DiskView& d, const BottomFriction& bottom,
                         const std::vector<double>& mean_omega) {
  FrameStress out;
  resize_all(out, bins.count);
  for (const Contact& c : contacts) {
    add_contact(bins, c, d, out);
    add_cut(bins, c, d, out);
    for (const std::uint32_t k : {c.i, c.j}) {
      if (!is_mobile(d.kind[k])) continue;
      const std::size_t b = bins.of(std::hypot(d.px(k), d.py(k)));
      if (b < bins.count) out.contacts[b] += 1.0;
    }
  }
  for (std::size_t k = 0; k < d.n; ++k) {
    if (!is_mobile(d.kind[k])) continue;
    const double x = d.px(k), y = d.py(k), r = std::hypot(x, y);
    double fx, fy;
    bottom_force_on(bottom, d, k, fx, fy);
    const double moment = x * fy - y * fx;
    for (std::size_t b = 0; b + 1 < bins.count; ++b) {
      const double rho = bins.edge(b + 1);
      if (r <= rho) out.bottom_inside[b] += moment;
      // The angular momentum the disks carry across the circle: their kinetic stress in a
      // window one bin wide about it, 2π ρ² ⟨m v'_r v'_θ⟩/(2π ρ w).
      const double window = 0.5 * (bins.edge(b + 2) - bins.edge(b));
      if (std::fabs(r - rho) < 0.5 * window && r > 0.0) {
        const double ux = x / r, uy = y / r;
        const double vx = d.vx[k * d.stride], vy = d.vy[k * d.stride];
        const double omega = 0.5 * (mean_omega[b] + mean_omega[b + 1]);
        const double v_r = vx * ux + vy * uy, v_t = -vx * uy + vy * ux - omega * r;
        out.torque[b] += rho * d.mass[k] * v_r * v_t / window;
      }
    }
    const std::size_t b = bins.of(r);
    if (b >= bins.count || !(r > 0.0)) continue;
    out.free_disks[b] += 1.0;
    const double ux = x / r, uy = y / r;
    const double vx = d.vx[k * d.stride], vy = d.vy[k * d.stride];
    const double v_r = vx * ux + vy * uy, v_t = -vx * uy + vy * ux - mean_omega[b] * r;
    const double w = d.mass[k] / bins.area(b);
    out.kin_rr[b] += w * v_r * v_r;
    out.kin_tt[b] += w * v_t * v_t;
    out.kin_rt[b] += w * v_t * v_r;
  }
  if (bins.count > 0) out.torque.back() = out.bottom_inside.back() = std::nan("");
  return out;
}

}  // namespace shearcell
