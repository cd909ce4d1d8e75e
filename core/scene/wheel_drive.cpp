#include "wheel_drive.hpp"

#include <algorithm>

namespace shearcell {

void WallProbe::refresh(const Simulation& sim) {
  const NeighbourList& list = sim.neighbours();
  if (list.rebuilds() == rebuilds_ && list.pair_count() == pair_count_) return;
  rebuilds_ = list.rebuilds();
  pair_count_ = list.pair_count();
  all_ = sim.listed_pairs();
  const auto& kind = sim.properties().kind;
  wheel_.clear();
  for (DiskPair p : all_) {
    if (p.first > p.second) std::swap(p.first, p.second);
    if (is_mobile(kind[p.first]) && kind[p.second] == DiskKind::wheel) wheel_.push_back(p);
  }
  std::sort(wheel_.begin(), wheel_.end());
}

WallReactions WallProbe::measure(const Simulation& sim) {
  refresh(sim);
  const State& st = sim.state();
  const DiskView disks = DiskView::of(st.disks, sim.properties());
  const std::vector<Contact> contacts =
      evaluate_contacts(sim.model().contact, disks, all_);
  return wall_reactions(contacts, disks, sim.model().bottom, sim.wall_geometry().wheel_radius_m,
                        st.walls.ring_radius_m);
}

double WallProbe::grains_on_wheel(const Simulation& sim) {
  refresh(sim);
  const ContactLaw& law = sim.model().contact;
  double on_grains = 0.0;  // summed as wall_reactions sums the wheel's contacts
  for (const auto& [i, j] : wheel_) {
    const DiskKinematics ki = sim.kinematics(i), kj = sim.kinematics(j);
    PairForce f;
    if (!law_force(law, ki, kj, f)) continue;
    double cx, cy;
    contact_point(ki, kj, f, cx, cy);
    on_grains += cx * f.fy - cy * f.fx;
  }
  return -on_grains;
}

double driven_omega(const WheelDrive& drive, double omega, double target,
                    double grains_on_wheel_Nm, double dt_s) {
  const double inertia = drive.inertia_kg_m2;
  const double wanted = inertia * (target - omega) / dt_s - grains_on_wheel_Nm;
  const double motor = std::clamp(wanted, -drive.max_torque_Nm, drive.max_torque_Nm);
  return omega + dt_s * (grains_on_wheel_Nm + motor) / inertia;
}

bool motor_step(Simulation& sim, const WheelDrive& drive, double target, WallProbe& probe) {
  const double omega = sim.wall_state().wheel_omega_rad_s;
  const double next =
      driven_omega(drive, omega, target, probe.grains_on_wheel(sim), sim.model().dt_s);
  if (next == omega) return false;
  sim.set_wheel_omega(next);
  return true;
}

void advance_driven(Simulation& sim, const WheelDrive& drive, double target,
                    std::uint64_t steps, WallProbe& probe) {
  if (drive.kind == DriveKind::rate || sim.wall_geometry().empty()) {
    sim.advance(steps);
    return;
  }
  sim.advance(steps, [&](Simulation& s) { motor_step(s, drive, target, probe); });
}

}  // namespace shearcell
