#include "contacts.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace shearcell {

DiskView DiskView::of(const DiskState& s, const DiskProperties& p) {
  DiskView v;
  v.n = s.size();
  v.x = s.x.data(), v.y = s.y.data(), v.vx = s.vx.data(), v.vy = s.vy.data();
  v.spin = s.spin.data();
  v.radius = p.radius_m.data(), v.mass = p.mass_kg.data(), v.kind = p.kind.data();
  return v;
}

DiskView DiskView::of_frame(const double* position, const double* velocity, const double* spin,
                            const DiskProperties& p) {
  DiskView v;
  v.n = p.size();
  v.x = position, v.y = position + 1, v.vx = velocity, v.vy = velocity + 1;
  v.stride = 2;
  v.spin = spin;
  v.radius = p.radius_m.data(), v.mass = p.mass_kg.data(), v.kind = p.kind.data();
  return v;
}

namespace {

bool both_immobile(const DiskView& d, std::size_t i, std::size_t j) {
  return !is_mobile(d.kind[i]) && !is_mobile(d.kind[j]);
}

bool touch(const DiskView& d, std::size_t i, std::size_t j) {
  const double dx = d.px(i) - d.px(j), dy = d.py(i) - d.py(j);
  const double reach = d.radius[i] + d.radius[j];
  return dx * dx + dy * dy < reach * reach;
}

}  // namespace

std::vector<DiskPair> touching_candidates(const DiskView& d) {
  if (d.n == 0) return {};
  double r_max = 0.0, x0 = d.px(0), y0 = d.py(0);
  for (std::size_t k = 0; k < d.n; ++k) {
    r_max = std::max(r_max, d.radius[k]);
    x0 = std::min(x0, d.px(k)), y0 = std::min(y0, d.py(k));
  }
  const double cell = 2.0 * r_max;
  if (!(cell > 0.0)) return {};
  // Cells keyed by (column, row); each holds its disks in ascending id.
  std::map<std::pair<long, long>, std::vector<std::uint32_t>> grid;
  const auto key = [&](std::size_t k) {
    return std::pair<long, long>{static_cast<long>(std::floor((d.px(k) - x0) / cell)),
                                 static_cast<long>(std::floor((d.py(k) - y0) / cell))};
  };
  for (std::size_t k = 0; k < d.n; ++k) grid[key(k)].push_back(static_cast<std::uint32_t>(k));
  std::vector<DiskPair> out;
  for (std::size_t i = 0; i < d.n; ++i) {
    const auto [cx, cy] = key(i);
    for (long ox = -1; ox <= 1; ++ox)
      for (long oy = -1; oy <= 1; ++oy) {
        const auto it = grid.find({cx + ox, cy + oy});
        if (it == grid.end()) continue;
        for (const std::uint32_t j : it->second)
          if (j > i && !both_immobile(d, i, j) && touch(d, i, j))
            out.emplace_back(static_cast<std::uint32_t>(i), j);
      }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Contact> evaluate_contacts(const ContactLaw& law, const DiskView& d,
                                       std::vector<DiskPair> candidates) {
  for (DiskPair& p : candidates)
    if (p.first > p.second) std::swap(p.first, p.second);
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  std::vector<Contact> out;
  for (const auto& [i, j] : candidates) {
    if (both_immobile(d, i, j)) continue;
    Contact c;
    const DiskKinematics ki = d.kinematics(i), kj = d.kinematics(j);
    if (!law_force(law, ki, kj, c.f)) continue;
    c.i = i, c.j = j;
    contact_point(ki, kj, c.f, c.cx, c.cy);
    out.push_back(c);
  }
  return out;
}

}  // namespace shearcell
