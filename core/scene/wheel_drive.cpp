#include "wheel_drive.hpp"

#include <algorithm>

namespace shearcell {

WallReactions WallProbe::measure(const Simulation& sim, bool walls_only) {
  const NeighbourList& list = sim.neighbours();
  if (list.rebuilds() != rebuilds_ || list.pair_count() != pair_count_) {
    rebuilds_ = list.rebuilds();
    pair_count_ = list.pair_count();
    all_ = sim.listed_pairs();
    const auto& kind = sim.properties().kind;
    walls_.clear();
    for (const DiskPair& p : all_)
      if (!is_mobile(kind[p.first]) || !is_mobile(kind[p.second])) walls_.push_back(p);
  }
  const State& st = sim.state();
  const DiskView disks = DiskView::of(st.disks, sim.properties());
  const std::vector<Contact> contacts =
      evaluate_contacts(sim.model().contact, disks, walls_only ? walls_ : all_);
  return wall_reactions(contacts, disks, sim.model().bottom, sim.wall_geometry().wheel_radius_m,
                        st.walls.ring_radius_m);
}

double driven_omega(const WheelDrive& drive, double omega, double target,
                    double grains_on_wheel_Nm, double dt_s) {
  const double inertia = drive.inertia_kg_m2;
  const double wanted = inertia * (target - omega) / dt_s - grains_on_wheel_Nm;
  const double motor = std::clamp(wanted, -drive.max_torque_Nm, drive.max_torque_Nm);
  return omega + dt_s * (grains_on_wheel_Nm + motor) / inertia;
}

void advance_driven(Simulation& sim, const WheelDrive& drive, double target,
                    std::uint64_t steps, WallProbe& probe) {
  if (drive.kind == DriveKind::rate || sim.wall_geometry().empty()) {
    sim.advance(steps);
    return;
  }
  for (std::uint64_t k = 0; k < steps; ++k) {
    sim.advance(1);
    const double grains_on_wheel = -probe.measure(sim, true).wheel_torque_Nm;
    const double omega = sim.state().walls.wheel_omega_rad_s;
    const double next = driven_omega(drive, omega, target, grains_on_wheel, sim.model().dt_s);
    if (next != omega) sim.set_wheel_omega(next);
  }
}

}  // namespace shearcell
