#include "disk_order.hpp"

#include <numeric>
#include <stdexcept>

namespace shearcell {
namespace {

template <class T, class A>
void renumber_array(std::vector<T, A>& v, const std::vector<std::uint32_t>& from) {
  if (from.size() > v.size()) throw std::logic_error("renumbering more slots than disks");
  std::vector<T> old(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(from.size()));
  for (std::size_t k = 0; k < from.size(); ++k) v[k] = old[from[k]];
}

}  // namespace

void DiskOrder::reset(std::size_t n) {
  id.resize(n);
  std::iota(id.begin(), id.end(), 0u);
  slot = id;
}

bool DiskOrder::is_identity() const {
  for (std::size_t k = 0; k < id.size(); ++k)
    if (id[k] != k) return false;
  return true;
}

void DiskOrder::renumber(const std::vector<std::uint32_t>& from) {
  renumber_array(id, from);
  for (std::size_t k = 0; k < from.size(); ++k) slot[id[k]] = static_cast<std::uint32_t>(k);
}

void renumber(DiskState& s, const std::vector<std::uint32_t>& from) {
  if (!s.gear.empty()) throw std::logic_error("gear5's derivatives are kept in id order");
  for (auto* v : {&s.x, &s.y, &s.vx, &s.vy, &s.angle, &s.spin, &s.fx, &s.fy, &s.torque})
    renumber_array(*v, from);
}

void renumber(DiskProperties& p, const std::vector<std::uint32_t>& from) {
  for (auto* v : {&p.radius_m, &p.mass_kg, &p.inv_mass, &p.inv_inertia}) renumber_array(*v, from);
  renumber_array(p.kind, from);
}

void renumber(HotLines& hot, const std::vector<std::uint32_t>& from) {
  renumber_array(hot, from);
}

void disks_by_id(const DiskState& by_slot, const DiskOrder& order, DiskState& by_id) {
  const std::size_t n = by_slot.size();
  if (by_id.size() != n) by_id.resize(n);
  by_id.gear = by_slot.gear;
  const std::uint32_t* id = order.id.data();
  const std::pair<const DiskDoubles*, DiskDoubles*> arrays[] = {
      {&by_slot.x, &by_id.x},   {&by_slot.y, &by_id.y},         {&by_slot.vx, &by_id.vx},
      {&by_slot.vy, &by_id.vy}, {&by_slot.angle, &by_id.angle}, {&by_slot.spin, &by_id.spin},
      {&by_slot.fx, &by_id.fx}, {&by_slot.fy, &by_id.fy},       {&by_slot.torque, &by_id.torque}};
  for (const auto& [src, dst] : arrays)
    for (std::size_t k = 0; k < n; ++k) (*dst)[id[k]] = (*src)[k];
}

}  // namespace shearcell
