#include "diff.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include "config.hpp"
#include "frames.hpp"
#include "input_error.hpp"
#include "json.hpp"
#include "run_dir.hpp"

namespace shearcell {

namespace {

// How run b relates to run a, from the run ids of their lines of descent.
std::string relation(const RunRecord& a, const RunRecord& b) {
  if (a.run_id == b.run_id) return "the same run id " + a.run_id + " (one is a copy of the other)";
  const auto line_of = [](const RunRecord& r) {
    std::vector<std::string> ids;
    for (const Ancestor& x : r.ancestry) ids.push_back(x.run_id);
    ids.push_back(r.run_id);
    return ids;
  };
  const auto la = line_of(a), lb = line_of(b);
  const auto point = [](const RunRecord& r, std::size_t k) {  // where r's line left ancestor k
    const Ancestor& x = r.ancestry[k];
    return "step " + std::to_string(x.step) + " (t = " + number_text(x.time_s) + " s, " +
           x.checkpoint + "; " + x.changes + ")";
  };
  for (std::size_t k = lb.size(); k-- > 0;)
    if (k < la.size() && la[k] == lb[k]) {
      if (k + 1 == la.size())
        return "B descends from A (run " + a.run_id + "): branched at " + point(b, k);
      if (k + 1 == lb.size())
        return "A descends from B (run " + b.run_id + "): branched at " + point(a, k);
      return "common ancestor run " + la[k] + ": A branched at " + point(a, k) + ", B at " +
             point(b, k);
    }
  return "no common ancestry (runs " + a.run_id + " and " + b.run_id + ")";
}

// Refuses two runs whose disks differ in number, size, mass or kind.
void require_same_scene(const std::string& dir_a, const std::string& dir_b,
                        const DiskProperties& pa, const DiskProperties& pb) {
  if (pa.size() != pb.size())
    throw InputError("diff: " + dir_a + " has " + std::to_string(pa.size()) + " disks, " + dir_b +
                     " has " + std::to_string(pb.size()) + ": not the same scene");
  if (pa.radius_m != pb.radius_m || pa.mass_kg != pb.mass_kg || pa.kind != pb.kind)
    throw InputError("diff: " + dir_a + " and " + dir_b +
                     " have disks of other sizes, masses or kinds: not the same scene");
}

// The units of the separations: d, Omega R and Omega in a sheared Couette cell; otherwise
// the smallest free diameter (or d), m/s and rad/s.
void set_units(DiffReport& rep, const Config& config, const DiskProperties& props) {
  rep.length_m = length_unit_m(config, props);
  if (config.scene == Scene::couette && config.protocol.shear_omega_rad_s > 0.0) {
    rep.rate_1_s = config.protocol.shear_omega_rad_s;
    rep.velocity_m_s = rep.rate_1_s * config.couette.wheel_radius_m;
  } else {
    rep.velocity_unit = "m/s";
    rep.rate_unit = "rad/s";
  }
  if (config.scene != Scene::couette) rep.length_unit = "smallest free diameter";
}

// A recorded state of both runs that differs: kept when it is the earliest so far.
void note_difference(DiffReport& rep, std::uint64_t step, double t, const std::string& item) {
  if (rep.differs && rep.first_difference_step <= step) return;
  rep.differs = true;
  rep.first_difference_step = step;
  rep.first_difference_time_s = t;
  rep.first_difference_item = item;
}

// The checkpoints both runs wrote at a step, their hashes compared.
void compare_checkpoints(DiffReport& rep, const RunRecord& a, const RunRecord& b) {
  std::map<std::uint64_t, std::pair<std::string, std::string>> ck;  // step -> file, hash of a
  for (const LoggedCheckpoint& c : a.checkpoints)
    ck.emplace(c.step, std::make_pair(c.file, c.state_hash));
  for (const LoggedCheckpoint& c : b.checkpoints) {
    const auto it = ck.find(c.step);
    if (it == ck.end()) continue;
    ++rep.common_checkpoints;
    if (it->second.second != c.state_hash)
      note_difference(rep, c.step, c.time_s,
                      "checkpoint at step " + std::to_string(c.step) + " (A " + it->second.first +
                          ", B " + c.file + ")");
  }
}

// Frame e of A against frame f of B at the same step: the largest and RMS separations of
// the free disks' positions, velocities and spins, in the report's units.
DiffRow frame_row(const Frame& e, const Frame& f, const DiskProperties& props,
                  const DiffReport& rep) {
  DiffRow row;
  row.step = f.step;
  row.time_s = f.time_s;
  row.same_state = e.state_hash == f.state_hash;
  double sp = 0, sv = 0, sw = 0;
  std::size_t n_free = 0;
  for (std::size_t k = 0; k < props.size(); ++k) {
    if (props.kind[k] != DiskKind::free) continue;
    ++n_free;
    const double dx = (e.position[2 * k] - f.position[2 * k]) / rep.length_m;
    const double dy = (e.position[2 * k + 1] - f.position[2 * k + 1]) / rep.length_m;
    const double ux = (e.velocity[2 * k] - f.velocity[2 * k]) / rep.velocity_m_s;
    const double uy = (e.velocity[2 * k + 1] - f.velocity[2 * k + 1]) / rep.velocity_m_s;
    const double w = (e.spin[k] - f.spin[k]) / rep.rate_1_s;
    const double p2 = dx * dx + dy * dy, v2 = ux * ux + uy * uy;
    if (p2 > row.max_position * row.max_position) {
      row.max_position = std::sqrt(p2);
      row.farthest_disk = k;
    }
    row.max_velocity = std::max(row.max_velocity, std::sqrt(v2));
    row.max_spin = std::max(row.max_spin, std::fabs(w));
    sp += p2, sv += v2, sw += w * w;
  }
  if (n_free > 0) {
    const double nf = static_cast<double>(n_free);
    row.rms_position = std::sqrt(sp / nf);
    row.rms_velocity = std::sqrt(sv / nf);
    row.rms_spin = std::sqrt(sw / nf);
  }
  return row;
}

}  // namespace

DiffReport diff_runs(const std::string& dir_a, const std::string& dir_b) {
  DiffReport rep;
  rep.dir_a = dir_a;
  rep.dir_b = dir_b;
  const RunRecord a = read_run_record(dir_a), b = read_run_record(dir_b);
  const DiskProperties pa = run_properties(a), pb = run_properties(b);
  require_same_scene(dir_a, dir_b, pa, pb);
  set_units(rep, load_config(dir_a + "/config.toml"), pa);
  rep.ancestry = relation(a, b);

  // The first recorded state that differs, of the checkpoints and frames both runs have at
  // a step; the RMS separation's growth after it.
  compare_checkpoints(rep, a, b);
  const std::vector<Frame> fa = read_frames(dir_a + "/frames"), fb = read_frames(dir_b + "/frames");
  std::map<std::uint64_t, const Frame*> by_step;
  for (const Frame& f : fa) by_step.emplace(f.step, &f);
  std::vector<double> t_after, s_after;
  for (const Frame& f : fb) {
    const auto it = by_step.find(f.step);
    if (it == by_step.end()) continue;
    const DiffRow row = frame_row(*it->second, f, pa, rep);
    if (!row.same_state)
      note_difference(rep, f.step, f.time_s, "frame at step " + std::to_string(f.step));
    if (rep.differs && f.step >= rep.first_difference_step) {
      t_after.push_back(row.time_s);
      s_after.push_back(row.rms_position);
    }
    rep.rows.push_back(row);
  }
  rep.common_frames = rep.rows.size();
  rep.identical = !rep.differs;
  rep.growth = fit_separation_growth(t_after, s_after);
  return rep;
}

void write_diff_csv(const DiffReport& r, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot write the diff table");
  out << "# shearcell diff: A = " << r.dir_a << ", B = " << r.dir_b << "\n";
  out << "# ancestry: " << r.ancestry << "\n";
  out << "# units: position in " << r.length_unit << " = " << number_text(r.length_m)
      << " m; velocity in " << r.velocity_unit << " = " << number_text(r.velocity_m_s)
      << " m/s; spin in " << r.rate_unit << " = " << number_text(r.rate_1_s)
      << " 1/s; over the free disks\n";
  if (r.growth.fitted)
    out << "# growth_rate_per_s = " << number_text(r.growth.rate_per_s) << ", fit "
        << number_text(r.growth.t_begin_s) << " to " << number_text(r.growth.t_end_s)
        << " s, r2 = " << number_text(r.growth.r2) << "\n"
        << "# growth_rate_err_per_s = " << number_text(r.growth.rate_err_per_s) << "\n";
  if (r.growth.saturated)
    out << "# saturation_time_s = " << number_text(r.growth.saturation_time_s) << "\n";
  out << "# local_rate_per_s: d ln(rms_position_sep)/dt from this frame to the next\n";
  out << "step,time_s,same_state,max_position_sep,rms_position_sep,max_velocity_sep,"
         "rms_velocity_sep,max_spin_sep,rms_spin_sep,farthest_disk,local_rate_per_s\n";
  std::vector<double> t, sep;
  for (const DiffRow& x : r.rows) t.push_back(x.time_s), sep.push_back(x.rms_position);
  const std::vector<double> rate = local_growth_rates(t, sep);
  char buf[512];
  for (std::size_t k = 0; k < r.rows.size(); ++k) {
    const DiffRow& x = r.rows[k];
    std::snprintf(buf, sizeof buf, "%llu,%.10g,%d,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%llu,%.6g\n",
                  static_cast<unsigned long long>(x.step), x.time_s, x.same_state ? 1 : 0,
                  x.max_position, x.rms_position, x.max_velocity, x.rms_velocity, x.max_spin,
                  x.rms_spin, static_cast<unsigned long long>(x.farthest_disk),
                  k < rate.size() ? rate[k] : std::nan(""));
    out << buf;
  }
}

}  // namespace shearcell
