#include "analyze_mechanics.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "contact_stress.hpp"
#include "hdf5_file.hpp"
#include "input_error.hpp"
#include "json.hpp"

namespace shearcell {
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kBlocks = 10;
constexpr double kStalled = 0.05;  // a wheel slower than this fraction of its target Ω

std::string text(double v) {
  return number_text(v, 6);
}

// A frame's wall values: what it recorded, or (a version-1 frame) recomputed from it.
std::vector<double> walls_of(const Frame& f, const DiskProperties& props, const Config& c,
                             double ring_radius_m) {
  if (!f.mechanics.empty()) return f.mechanics;
  const DiskView view =
      DiskView::of_frame(f.position.data(), f.velocity.data(), f.spin.data(), props);
  const WallReactions w = wall_reactions(find_contacts(c.model.contact, view), view, c.model.bottom,
                                         c.couette.wheel_radius_m, ring_radius_m);
  WallState walls;
  walls.wheel_omega_rad_s = std::nan("");  // not recorded in a version-1 frame
  return mechanics_row(w, walls);
}

// Mean and block error of each bin's per-frame values (series[frame][bin]).
struct BinStats {
  std::vector<double> mean, err;
};
BinStats bin_stats(const std::vector<std::vector<double>>& series, std::size_t bins) {
  BinStats s{std::vector<double>(bins), std::vector<double>(bins)};
  std::vector<double> one(series.size());
  for (std::size_t k = 0; k < bins; ++k) {
    for (std::size_t t = 0; t < series.size(); ++t) one[t] = series[t][k];
    block_mean(one, kBlocks, s.mean[k], s.err[k]);
  }
  return s;
}

struct ScalarStat {
  double mean = 0.0, err = 0.0;
};
ScalarStat scalar_stat(const std::vector<std::vector<double>>& rows, std::size_t column) {
  std::vector<double> one(rows.size());
  for (std::size_t t = 0; t < rows.size(); ++t) one[t] = rows[t][column];
  ScalarStat s;
  block_mean(one, kBlocks, s.mean, s.err);
  return s;
}

// Per-frame, per-bin series of every stress quantity.
struct StressSeries {
  std::vector<std::vector<double>> rr, tt, rt, p, torque, residual;
  std::vector<double> contacts, free_disks;  // summed over the window, per bin
};

StressSeries stress_series(const std::vector<const Frame*>& win, const DiskProperties& props,
                           const Config& c, const RadialBins& radial,
                           const std::vector<double>& mean_omega,
                           const std::vector<std::vector<double>>& walls) {
  const std::size_t nb = radial.count, nf = win.size();
  std::vector<FrameStress> fs(nf);
#pragma omp parallel for schedule(dynamic)
  for (std::size_t t = 0; t < nf; ++t) {
    const Frame& f = *win[t];
    const DiskView view =
        DiskView::of_frame(f.position.data(), f.velocity.data(), f.spin.data(), props);
    fs[t] = frame_stress(radial, find_contacts(c.model.contact, view), view, c.model.bottom,
                         mean_omega);
  }
  StressSeries s;
  for (auto* v : {&s.rr, &s.tt, &s.rt, &s.p, &s.torque, &s.residual})
    v->assign(nf, std::vector<double>(nb));
  s.contacts.assign(nb, 0.0), s.free_disks.assign(nb, 0.0);
  for (std::size_t t = 0; t < nf; ++t)
    for (std::size_t k = 0; k < nb; ++k) {
      const FrameStress& q = fs[t];
      s.rr[t][k] = q.rr[k] + q.kin_rr[k];
      s.tt[t][k] = q.tt[k] + q.kin_tt[k];
      s.rt[t][k] = q.rt[k] + q.kin_rt[k];
      s.p[t][k] = 0.5 * (s.rr[t][k] + s.tt[t][k]);
      s.torque[t][k] = q.torque[k];
      s.residual[t][k] = q.torque[k] - walls[t][kWheelTorque] - q.bottom_inside[k];
      s.contacts[k] += q.contacts[k], s.free_disks[k] += q.free_disks[k];
    }
  return s;
}

void write_series_csv(const fs::path& path, const std::vector<Frame>& all,
                      const std::vector<std::vector<double>>& rows) {
  std::ofstream f(path);
  f << "# every frame of the run: the walls' and the bottom's torques on the grains about the "
       "axis (counter-clockwise positive), the grains' pressure on each wall, contacts, and the "
       "wheel's rate (NaN where a version-1 frame did not record it)\n";
  f << "time_s," << kMechanicsColumns << "\n";
  for (std::size_t t = 0; t < all.size(); ++t) {
    f << text(all[t].time_s);
    for (const double v : rows[t]) f << "," << text(v);
    f << "\n";
  }
  if (!f) throw InputError(path.string() + ": could not be written");
}

// Mean and block error of every stress quantity, bin by bin.
struct StressStats {
  BinStats rr, tt, rt, p, torque, residual;
};

StressStats stress_stats(const StressSeries& s, std::size_t bins) {
  return {bin_stats(s.rr, bins), bin_stats(s.tt, bins),     bin_stats(s.rt, bins),
          bin_stats(s.p, bins),  bin_stats(s.torque, bins), bin_stats(s.residual, bins)};
}

void write_stress_csv(const fs::path& path, std::size_t frames, const RingBins& bins,
                      const RadialBins& radial, const StressSeries& s, const StressStats& q) {
  std::ofstream f(path);
  f << "# stress across the gap over " << frames << " frames (README \"Mechanics\"): "
    << "compression positive, N/m (2D); contact part by the line integral over each "
       "contact's branch, plus the kinetic part about the bins' mean rotation; sigma_rt: "
       "force theta on normal r; pressure = (rr + tt)/2; mu_eff = sigma_rt/pressure; z: "
       "contacts per free disk centred in the bin; torque_Nm: T(r) across the circle at "
       "torque_x_d (the bin's outer edge), torque_expected_Nm = wheel torque + the bottom's "
       "torque inside r, "
       "torque_residual_Nm = their difference frame by frame, averaged\n";
  f << "x_d,sigma_rr,sigma_rr_err,sigma_tt,sigma_tt_err,sigma_rt,sigma_rt_err,pressure,"
       "pressure_err,mu_eff,mu_eff_err,z,torque_x_d,torque_Nm,torque_Nm_err,torque_expected_Nm,"
       "torque_residual_Nm,torque_residual_Nm_err\n";
  const BinStats &rr = q.rr, &tt = q.tt, &rt = q.rt, &p = q.p, &torque = q.torque,
                 &residual = q.residual;
  for (std::size_t k = 0; k < radial.count; ++k) {
    const double mu = rt.mean[k] / p.mean[k];
    const double mu_err = std::fabs(mu) * std::hypot(rt.err[k] / rt.mean[k], p.err[k] / p.mean[k]);
    f << text(bins.centre_d(k)) << "," << text(rr.mean[k]) << "," << text(rr.err[k]) << ","
      << text(tt.mean[k]) << "," << text(tt.err[k]) << "," << text(rt.mean[k]) << ","
      << text(rt.err[k]) << "," << text(p.mean[k]) << "," << text(p.err[k]) << "," << text(mu)
      << "," << text(mu_err) << ","
      << text(s.free_disks[k] > 0 ? s.contacts[k] / s.free_disks[k] : 0.0) << ","
      << text((radial.edge(k + 1) - radial.r0_m) / bins.d_m) << "," << text(torque.mean[k]) << ","
      << text(torque.err[k]) << "," << text(torque.mean[k] - residual.mean[k]) << ","
      << text(residual.mean[k]) << "," << text(residual.err[k]) << "\n";
  }
  if (!f) throw InputError(path.string() + ": could not be written");
}

void write_stress_h5(const std::string& h5_path, const StressStats& q,
                     const std::vector<std::vector<double>>& all_rows) {
  Hdf5File h = Hdf5File::open_write(h5_path);
  h.create_group("/stress");
  h.write("/stress/sigma_rr", q.rr.mean), h.write("/stress/sigma_rr_err", q.rr.err);
  h.write("/stress/sigma_tt", q.tt.mean), h.write("/stress/sigma_tt_err", q.tt.err);
  h.write("/stress/sigma_rt", q.rt.mean), h.write("/stress/sigma_rt_err", q.rt.err);
  h.write("/stress/pressure", q.p.mean), h.write("/stress/pressure_err", q.p.err);
  h.write("/stress/torque_Nm", q.torque.mean), h.write("/stress/torque_Nm_err", q.torque.err);
  std::vector<double> flat;
  for (const auto& r : all_rows) flat.insert(flat.end(), r.begin(), r.end());
  h.create_group("/walls");
  h.write("/walls/mechanics", flat, kMechanicsCount);
  h.attr("/walls/mechanics", "columns", kMechanicsColumns);
  h.close();
}

// The torque that slides the whole packing over the bottom as a body at the ring's radius,
// μ_b g M R_o: the largest the bottom friction can resist with.
double slide_torque(const DiskProperties& props, const Config& c) {
  double free_mass = 0.0;
  for (std::size_t k = 0; k < props.size(); ++k)
    if (props.kind[k] == DiskKind::free) free_mass += props.mass_kg[k];
  return c.model.bottom.mu_b * c.model.bottom.g_m_s2 * free_mass * c.couette.ring_radius_m;
}

// The worst torque-balance residual in units of its error, the error no smaller than a
// millionth of the cell's torque scale (the walls', or the bottom's sliding torque): a cell
// at rest has torques of 1e-14 N m whose errors are rounding.
double balance_residual(const BinStats& residual, double scale) {
  double worst = 0.0;
  for (std::size_t k = 0; k < residual.mean.size(); ++k) {
    const double err = std::max(residual.err[k], 1e-6 * scale);
    if (err > 0.0 && std::isfinite(residual.mean[k]))
      worst = std::max(worst, std::fabs(residual.mean[k]) / err);
  }
  return worst;
}

// The wheel's rate over the frames that recorded it, and how many of them it stalled in.
struct WheelRate {
  std::size_t stalled = 0, recorded = 0;
  double sum = 0.0;
};

WheelRate wheel_rate(const std::vector<std::vector<double>>& rows, double omega) {
  WheelRate w;
  for (const auto& r : rows)
    if (!std::isnan(r[kWheelOmega])) {
      ++w.recorded, w.sum += r[kWheelOmega];
      w.stalled += std::fabs(r[kWheelOmega]) < kStalled * omega;
    }
  return w;
}

}  // namespace

MechanicsSummary analyze_mechanics(const std::vector<Frame>& all,
                                   const std::vector<const Frame*>& win,
                                   const DiskProperties& props, const Config& c,
                                   const RingBins& bins, const ProfileStats& kin, double omega,
                                   const std::string& out_dir, const std::string& h5_path) {
  const double ring_r = c.couette.ring_radius_m, wheel_r = c.couette.wheel_radius_m;
  std::vector<std::vector<double>> all_rows(all.size());
#pragma omp parallel for schedule(dynamic)
  for (std::size_t t = 0; t < all.size(); ++t) all_rows[t] = walls_of(all[t], props, c, ring_r);
  std::vector<std::vector<double>> rows;
  for (const Frame* f : win) rows.push_back(all_rows[static_cast<std::size_t>(f - all.data())]);

  const std::size_t nb = bins.count();
  const RadialBins radial{wheel_r, bins.bin_d * bins.d_m, nb, ring_r};
  std::vector<double> mean_omega(nb);
  for (std::size_t k = 0; k < nb; ++k)
    mean_omega[k] = kin.v[k] * omega * wheel_r / radial.centre(k);
  const StressSeries s = stress_series(win, props, c, radial, mean_omega, rows);
  const StressStats q = stress_stats(s, nb);

  const ScalarStat wheel = scalar_stat(rows, kWheelTorque), ring = scalar_stat(rows, kRingTorque),
                   bottom = scalar_stat(rows, kBottomTorque),
                   p_wheel = scalar_stat(rows, kWheelPressure),
                   p_ring = scalar_stat(rows, kRingPressure);
  const double slide = slide_torque(props, c);
  const double worst =
      balance_residual(q.residual, std::max({std::fabs(wheel.mean), std::fabs(ring.mean), slide}));
  double contacts = 0.0, disks = 0.0;
  for (std::size_t k = 0; k < nb; ++k) contacts += s.contacts[k], disks += s.free_disks[k];
  const double two_pi = 2.0 * std::acos(-1.0);
  const double mu_wheel = wheel.mean / (two_pi * wheel_r * wheel_r * p_wheel.mean);
  const WheelRate rate = wheel_rate(rows, omega);

  const fs::path out(out_dir);
  write_stress_csv(out / "stress.csv", win.size(), bins, radial, s, q);
  write_series_csv(out / "wall_series.csv", all, all_rows);
  write_stress_h5(h5_path, q, all_rows);
  MechanicsSummary m;
  auto& k = m.keys;
  k.emplace_back("wheel_torque_Nm", text(wheel.mean));
  k.emplace_back("wheel_torque_Nm_err", text(wheel.err));
  k.emplace_back("ring_torque_Nm", text(ring.mean));
  k.emplace_back("bottom_torque_Nm", text(bottom.mean));
  k.emplace_back("bottom_slide_torque_Nm", text(slide));
  k.emplace_back("wheel_pressure_N_m", text(p_wheel.mean));
  k.emplace_back("wheel_pressure_N_m_err", text(p_wheel.err));
  k.emplace_back("ring_pressure_N_m", text(p_ring.mean));
  k.emplace_back("ring_pressure_N_m_err", text(p_ring.err));
  k.emplace_back("mu_eff_wheel", std::isfinite(mu_wheel) ? text(mu_wheel) : "");
  k.emplace_back("z_mean", text(disks > 0 ? contacts / disks : 0.0));
  k.emplace_back("torque_balance_residual", text(worst));
  k.emplace_back("wheel_omega_mean_rad_s",
                 rate.recorded > 0 ? text(rate.sum / static_cast<double>(rate.recorded)) : "");
  k.emplace_back("wheel_stalled_fraction",
                 rate.recorded > 0
                     ? text(static_cast<double>(rate.stalled) / static_cast<double>(rate.recorded))
                     : "");
  return m;
}

}  // namespace shearcell
