#include "analyze.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "analyze_mechanics.hpp"
#include "config.hpp"
#include "couette_scene.hpp"
#include "frames.hpp"
#include "hdf5_file.hpp"
#include "histogram.hpp"
#include "input_error.hpp"
#include "json.hpp"
#include "plot_script.hpp"
#include "profile_stats.hpp"
#include "ring_profiles.hpp"
#include "run_dir.hpp"
#include "shear_band.hpp"

namespace shearcell {
namespace fs = std::filesystem;

namespace {

std::string short_text(double v) {
  return number_text(v, 6);
}

// Ranges of the distributions next to the wheel (the paper's Fig. 6 axes).
constexpr double kVLo = -0.25, kVHi = 1.25, kSLo = -1.0, kSHi = 1.0;
constexpr std::size_t kHistBins = 60;

struct Result {
  std::string dir;
  std::vector<std::pair<std::string, std::string>> summary;  // printed keys, in order
  double nu_bar = 0, omega = 0;
};

void parse_window(const std::string& w, double& t0, double& t1) {
  const auto colon = w.find(':');
  try {
    if (colon == std::string::npos) throw std::invalid_argument(w);
    t0 = std::stod(w.substr(0, colon));
    t1 = std::stod(w.substr(colon + 1));
  } catch (const std::exception&) {
    throw InputError("--window '" + w + "': expected T0:T1 in simulated seconds");
  }
  if (!(t1 > t0)) throw InputError("--window '" + w + "': T1 must be after T0");
}

// Mean fraction of the wheel's wall disks that touch a free disk.
double wheel_contact_fraction(const Frame& f, const DiskProperties& p, double R, double d) {
  std::vector<std::size_t> near, wheel;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double r = std::hypot(f.position[2 * k], f.position[2 * k + 1]);
    if (p.kind[k] == DiskKind::wheel) wheel.push_back(k);
    if (p.kind[k] == DiskKind::free && r < R + 2.0 * d) near.push_back(k);
  }
  std::size_t touching = 0;
  for (std::size_t w : wheel)
    for (std::size_t j : near) {
      const double dx = f.position[2 * w] - f.position[2 * j];
      const double dy = f.position[2 * w + 1] - f.position[2 * j + 1];
      const double reach = p.radius_m[w] + p.radius_m[j];
      if (dx * dx + dy * dy < reach * reach) {
        ++touching;
        break;
      }
    }
  return wheel.empty() ? 0.0 : static_cast<double>(touching) / static_cast<double>(wheel.size());
}

std::ofstream open_out(const fs::path& p) {
  std::ofstream out(p);
  if (!out) throw InputError(p.string() + ": cannot write");
  return out;
}

// What analyze reads of a run: its config, its disks, every closed frame, and when its
// shear began (a branch's first event, if it is one).
struct RunData {
  Config config;
  DiskProperties props;
  std::vector<std::uint8_t> free_disk;
  std::vector<Frame> all;
  double shear_start = 0.0;
};

RunData load_run(const std::string& dir) {
  const RunRecord rec = read_run_record(dir);
  RunData run;
  run.config = load_config(dir + "/config.toml");
  if (run.config.scene != Scene::couette)
    throw InputError(dir + ": analyze needs a couette run (its profiles are ring averages)");
  run.props = run_properties(rec);
  for (const EventLine& e : rec.log.events)
    if (e.type == "phase_started" && e.payload.find("\"shear\"") != std::string::npos)
      run.shear_start = e.time_s;
  if (rec.log.events.front().type == "branched") run.shear_start = rec.log.events.front().time_s;
  run.all = read_frames(dir + "/frames");
  if (run.all.empty()) throw InputError(dir + ": the run has no closed frame segment to analyze");
  run.free_disk.resize(run.props.size());
  for (std::size_t k = 0; k < run.props.size(); ++k)
    run.free_disk[k] = run.props.kind[k] == DiskKind::free;
  return run;
}

FrameInput frame_input(const Frame& f, const RunData& run) {
  return FrameInput{f.position.data(),         f.velocity.data(),    f.spin.data(),
                    run.props.radius_m.data(), run.free_disk.data(), run.props.size()};
}

// The frames of the window T0:T1, clipped to what the run has; with none there, the second
// half of its shear (and a note that says so).
struct Window {
  std::vector<const Frame*> frames;
  std::string note;
};

Window select_window(const std::string& dir, const RunData& run, const std::string& spec) {
  double t0 = 0, t1 = 0;
  parse_window(spec, t0, t1);
  Window w;
  const double t_last = run.all.back().time_s, t_first = run.all.front().time_s;
  if (t0 > t_last || t1 < t_first) {
    t0 = run.shear_start + 0.5 * (t_last - run.shear_start);
    t1 = t_last;
    w.note = "the run has no frames in " + spec + " s; using the second half of its shear";
  } else if (t1 > t_last + 1e-9 || t0 < t_first - 1e-9) {
    w.note = "window clipped to the run's frames";
  }
  t1 = std::min(t1, t_last);
  for (const Frame& f : run.all)
    if (f.time_s >= t0 - 1e-9 && f.time_s <= t1 + 1e-9) w.frames.push_back(&f);
  if (w.frames.size() < 2)
    throw InputError(dir + ": fewer than 2 frames in the window " + short_text(t0) + ":" +
                     short_text(t1));
  return w;
}

// The window's ring profiles and, per frame, the wheel's contact fraction (frames are
// independent; results by index, so the threads change nothing).
struct Profiles {
  ProfileStats st;
  std::vector<double> x;  // bin centres, in d
  std::vector<double> contact;
};

Profiles window_profiles(const RunData& run, const Window& w, const RingBins& bins, double omega,
                         int threads) {
  std::vector<FrameProfile> prof(w.frames.size());
  Profiles p;
  p.contact.resize(w.frames.size());
  omp_set_num_threads(threads);
#pragma omp parallel for schedule(dynamic)
  for (std::size_t t = 0; t < w.frames.size(); ++t) {
    prof[t] = frame_profile(bins, frame_input(*w.frames[t], run), omega);
    p.contact[t] = wheel_contact_fraction(*w.frames[t], run.props, bins.wheel_radius_m, bins.d_m);
  }
  p.st = profile_stats(prof, 10);
  p.x.resize(bins.count());
  for (std::size_t k = 0; k < p.x.size(); ++k) p.x[k] = bins.centre_d(k);
  return p;
}

// Distributions of v_theta and spin for free disks centred at 0 < x < 1 (within one d of
// the wheel: the paper's Fig. 6).
struct NearWheel {
  Histogram v{kVLo, kVHi, kHistBins}, s{kSLo, kSHi, kHistBins};
  Histogram2D joint{kVLo, kVHi, kHistBins, kSLo, kSHi, kHistBins};
};

NearWheel near_wheel(const RunData& run, const Window& w, const RingBins& bins, double omega) {
  NearWheel h;
  const double v_unit = omega * bins.wheel_radius_m,
               s_unit = omega * 2.0 * bins.wheel_radius_m / bins.d_m;
  for (const Frame* f : w.frames)
    for (std::size_t k = 0; k < run.props.size(); ++k) {
      if (!run.free_disk[k]) continue;
      const double px = f->position[2 * k], py = f->position[2 * k + 1];
      const double xd = (std::hypot(px, py) - bins.wheel_radius_m) / bins.d_m;
      if (!(xd > 0.0 && xd < 1.0)) continue;
      const double v =
          tangential_velocity(px, py, f->velocity[2 * k], f->velocity[2 * k + 1]) / v_unit;
      const double s = f->spin[k] / s_unit;
      h.v.add(v);
      h.s.add(s);
      h.joint.add(v, s);
    }
  return h;
}

// The standard error of the band widths over the blocks that found one (a width < 0 found
// none); 0 for fewer than 2.
double width_spread(const std::vector<double>& widths) {
  double m = 0, ss = 0;
  std::size_t n = 0;
  for (double a : widths)
    if (a >= 0) m += a, ++n;
  if (n < 2) return 0.0;
  m /= static_cast<double>(n);
  for (double a : widths)
    if (a >= 0) ss += (a - m) * (a - m);
  return std::sqrt(ss / (static_cast<double>(n) * static_cast<double>(n - 1)));
}

// The shear band: the exponential fit of v(x), the widths by velocity and by density, and
// the widths' spread over the blocks.
struct Band {
  ExpFit fit;
  double v0 = 0, bw_v = 0, bw_v_err = 0, bw_n = 0, bw_n_err = 0, plateau = 0;
};

Band shear_band(const Profiles& p, double x_max) {
  const ProfileStats& st = p.st;
  Band b;
  b.fit = fit_exponential_decay(p.x, st.v, st.v_err);
  b.v0 = b.fit.ok ? b.fit.v0 : (st.v.empty() ? 0.0 : st.v[0]);
  b.bw_v = band_width_velocity(p.x, st.v, st.v_err, b.v0);
  b.bw_n = band_width_density(p.x, st.nu, x_max, 0.02, &b.plateau);
  std::vector<double> bw_v_blocks, bw_n_blocks;
  for (const ProfileStats& block : st.per_block) {
    bw_v_blocks.push_back(band_width_velocity(p.x, block.v, st.v_err, b.v0));
    bw_n_blocks.push_back(band_width_density(p.x, block.nu, x_max));
  }
  b.bw_v_err = width_spread(bw_v_blocks);
  b.bw_n_err = width_spread(bw_n_blocks);
  return b;
}

// Density evolution (the paper's Fig. 2): nu(x) at 6 times from the start of shear, each
// the mean of the 5 frames nearest to it.
struct Evolution {
  std::vector<double> t;
  std::vector<std::vector<double>> nu;
};

Evolution density_evolution(const RunData& run, const RingBins& bins, double omega) {
  std::vector<const Frame*> shear;
  for (const Frame& f : run.all)
    if (f.time_s >= run.shear_start - 1e-9) shear.push_back(&f);
  Evolution e;
  const std::size_t nb = bins.count();
  const std::size_t n_times = std::min<std::size_t>(6, shear.size());
  for (std::size_t i = 0; i < n_times; ++i) {
    const std::size_t c = n_times == 1 ? 0 : i * (shear.size() - 1) / (n_times - 1);
    const std::size_t a = c >= 2 ? c - 2 : 0, b = std::min(shear.size() - 1, c + 2);
    std::vector<double> nu(nb, 0.0);
    for (std::size_t j = a; j <= b; ++j) {
      const FrameProfile p = frame_profile(bins, frame_input(*shear[j], run), omega);
      for (std::size_t k = 0; k < nb; ++k) nu[k] += p.nu[k] / static_cast<double>(b - a + 1);
    }
    e.t.push_back(shear[c]->time_s);
    e.nu.push_back(nu);
  }
  return e;
}

void write_profiles(const fs::path& out, const std::string& dir, const Window& w, const Profiles& p,
                    const RingBins& bins) {
  const ProfileStats& st = p.st;
  auto f = open_out(out / "profiles.csv");
  f << "# shearcell analyze " << dir << ": ring averages over " << w.frames.size()
    << " frames, t = " << short_text(w.frames.front()->time_s) << " .. "
    << short_text(w.frames.back()->time_s) << " s; bins of " << short_text(bins.bin_d)
    << " d (d = " << short_text(bins.d_m) << " m); errors: block averages, " << st.blocks
    << " blocks of " << st.block_frames << " frames\n";
  f << "# x_d = (r - R)/d at the bin centre; nu: area fraction (each disk's area split between "
       "the bins it crosses, wall disks included); v_theta_norm = v_theta/(Omega R); "
       "spin_norm = S d/(Omega D), D = 2R; count: free disks centred in the bin per frame\n";
  f << "x_d,nu,nu_err,v_theta_norm,v_theta_norm_err,spin_norm,spin_norm_err,count\n";
  for (std::size_t k = 0; k < p.x.size(); ++k)
    f << short_text(p.x[k]) << "," << short_text(st.nu[k]) << "," << short_text(st.nu_err[k]) << ","
      << short_text(st.v[k]) << "," << short_text(st.v_err[k]) << "," << short_text(st.s[k]) << ","
      << short_text(st.s_err[k]) << "," << short_text(st.count[k]) << "\n";
}

void write_distributions(const fs::path& out, const std::string& dir, const Window& w,
                         const NearWheel& h) {
  auto f = open_out(out / "distributions.csv");
  f << "# shearcell analyze " << dir << ": free disks centred at 0 < x < 1, " << w.frames.size()
    << " frames; probability densities (1/unit, 1/unit^2 for joint); samples " << h.v.total
    << ", outside the range: v " << h.v.outside << ", spin " << h.s.outside << "\n";
  f << "quantity,lo,hi,lo2,hi2,density\n";
  for (std::size_t k = 0; k < kHistBins; ++k)
    f << "v_theta_norm," << short_text(h.v.edge(k)) << "," << short_text(h.v.edge(k + 1)) << ",,,"
      << short_text(h.v.density(k)) << "\n";
  for (std::size_t k = 0; k < kHistBins; ++k)
    f << "spin_norm," << short_text(h.s.edge(k)) << "," << short_text(h.s.edge(k + 1)) << ",,,"
      << short_text(h.s.density(k)) << "\n";
  for (std::size_t i = 0; i < kHistBins; ++i)
    for (std::size_t j = 0; j < kHistBins; ++j)
      f << "joint," << short_text(h.v.edge(i)) << "," << short_text(h.v.edge(i + 1)) << ","
        << short_text(h.s.edge(j)) << "," << short_text(h.s.edge(j + 1)) << ","
        << short_text(h.joint.density(i, j)) << "\n";
}

void write_evolution(const fs::path& out, double shear_start, const Evolution& e,
                     const std::vector<double>& x) {
  auto f = open_out(out / "density_evolution.csv");
  f << "# nu(x) at times from the start of shear (t = " << short_text(shear_start)
    << " s), each the mean of the 5 frames nearest to it\n";
  f << "time_s,x_d,nu\n";
  for (std::size_t i = 0; i < e.t.size(); ++i)
    for (std::size_t k = 0; k < x.size(); ++k)
      f << short_text(e.t[i]) << "," << short_text(x[k]) << "," << short_text(e.nu[i][k]) << "\n";
}

void write_cell(const fs::path& out, const RunData& run, const Frame& last, double v_unit) {
  auto f = open_out(out / "cell.csv");
  f << "# the last frame of the window, t = " << short_text(last.time_s)
    << " s; kind 0 free, 2 wheel, 3 ring\n";
  f << "x_m,y_m,radius_m,v_theta_norm,kind\n";
  for (std::size_t k = 0; k < run.props.size(); ++k) {
    const double px = last.position[2 * k], py = last.position[2 * k + 1];
    f << short_text(px) << "," << short_text(py) << "," << short_text(run.props.radius_m[k]) << ","
      << short_text(tangential_velocity(px, py, last.velocity[2 * k], last.velocity[2 * k + 1]) /
                    v_unit)
      << "," << static_cast<int>(run.props.kind[k]) << "\n";
  }
}

// The printed keys of the kinematics, in order.
using Keys = std::vector<std::pair<std::string, std::string>>;

Keys kinematic_keys(const std::string& dir, const Window& w, const Profiles& p, const Band& b,
                    const RegimeVerdict& regime, double omega, double nu_mean, double nu_check,
                    double contact_mean, double contact_err) {
  const ProfileStats& st = p.st;
  const ExpFit& fit = b.fit;
  Keys s;
  s.emplace_back("run_dir", dir);
  s.emplace_back("window_s",
                 short_text(w.frames.front()->time_s) + ":" + short_text(w.frames.back()->time_s));
  if (!w.note.empty()) s.emplace_back("window_note", w.note);
  s.emplace_back("frames", std::to_string(w.frames.size()));
  s.emplace_back("blocks",
                 std::to_string(st.blocks) + " of " + std::to_string(st.block_frames) + " frames");
  s.emplace_back("omega_rad_s", short_text(omega));
  s.emplace_back("nu_mean", short_text(nu_mean));
  s.emplace_back("nu_check", short_text(nu_check));
  s.emplace_back("v0", fit.ok ? short_text(fit.v0) : "");
  s.emplace_back("v0_err", fit.ok ? short_text(fit.v0_err) : "");
  s.emplace_back("lambda_d", fit.ok ? short_text(fit.lambda) : "");
  s.emplace_back("lambda_d_err", fit.ok ? short_text(fit.lambda_err) : "");
  s.emplace_back("fit_range_d",
                 fit.ok ? short_text(fit.x_begin) + ":" + short_text(fit.x_end) : "");
  s.emplace_back("fit_chi2_dof", fit.ok ? short_text(fit.chi2_dof) : "");
  s.emplace_back("band_width_velocity_d", b.bw_v >= 0 ? short_text(b.bw_v) : "");
  s.emplace_back("band_width_velocity_d_err", b.bw_v >= 0 ? short_text(b.bw_v_err) : "");
  s.emplace_back("band_width_density_d", b.bw_n >= 0 ? short_text(b.bw_n) : "");
  s.emplace_back("band_width_density_d_err", b.bw_n >= 0 ? short_text(b.bw_n_err) : "");
  s.emplace_back("nu_plateau", short_text(b.plateau));
  s.emplace_back("wheel_contact_fraction", short_text(contact_mean));
  s.emplace_back("wheel_contact_fraction_err", short_text(contact_err));
  s.emplace_back("first_bin_v_theta_norm", st.v.empty() ? "" : short_text(st.v[0]));
  s.emplace_back("regime", regime.regime);
  s.emplace_back("regime_reason", regime.reason);
  return s;
}

void write_analysis_h5(const fs::path& path, const Keys& keys, const Profiles& p,
                       const NearWheel& h) {
  const ProfileStats& st = p.st;
  Hdf5File f = Hdf5File::create(path.string());
  f.attr("/", "format", "shearcell-analysis");
  f.attr("/", "format_version", std::uint64_t{1});
  for (const auto& [k, v] : keys) f.attr("/", k, v);
  f.create_group("/profiles");
  f.write("/profiles/x_d", p.x);
  f.write("/profiles/nu", st.nu);
  f.write("/profiles/nu_err", st.nu_err);
  f.write("/profiles/v_theta_norm", st.v);
  f.write("/profiles/v_theta_norm_err", st.v_err);
  f.write("/profiles/spin_norm", st.s);
  f.write("/profiles/spin_norm_err", st.s_err);
  f.create_group("/distributions");
  std::vector<double> dv(kHistBins), ds(kHistBins), dj(kHistBins * kHistBins);
  for (std::size_t k = 0; k < kHistBins; ++k) dv[k] = h.v.density(k), ds[k] = h.s.density(k);
  for (std::size_t i = 0; i < kHistBins; ++i)
    for (std::size_t j = 0; j < kHistBins; ++j) dj[i * kHistBins + j] = h.joint.density(i, j);
  f.write("/distributions/v_theta_norm", dv);
  f.write("/distributions/spin_norm", ds);
  f.write("/distributions/joint", dj, kHistBins);
  f.close();
}

// The mean packing fraction over the bins, weighted by their areas.
double area_mean_nu(const RingBins& bins, const std::vector<double>& nu) {
  double area_sum = 0, nu_area = 0;
  for (std::size_t k = 0; k < bins.count(); ++k)
    area_sum += bins.area_m2(k), nu_area += nu[k] * bins.area_m2(k);
  return nu_area / area_sum;
}

Result analyze_one(const std::string& dir, const AnalyzeOptions& opt) {
  const auto t_start = std::chrono::steady_clock::now();
  const RunData run = load_run(dir);
  const Window win = select_window(dir, run, opt.window);
  const RingBins bins{run.config.couette.wheel_radius_m, run.config.couette.ring_radius_m,
                      run.config.couette.small.diameter_m, opt.bin_d};
  const double omega = run.config.protocol.shear_omega_rad_s;
  if (!(omega > 0.0)) throw InputError(dir + ": shear.omega is 0: no profile in units of Omega R");

  const Profiles prof = window_profiles(run, win, bins, omega, opt.threads);
  const NearWheel near = near_wheel(run, win, bins, omega);
  const Band band = shear_band(prof, (bins.ring_radius_m - bins.wheel_radius_m) / bins.d_m);
  double contact_mean = 0, contact_err = 0;
  block_mean(prof.contact, 10, contact_mean, contact_err);
  const RegimeVerdict regime =
      classify_regime({contact_mean, band.v0, prof.st.v.empty() ? 0.0 : prof.st.v[0], band.bw_v});
  const double nu_check = couette_layout(run.config.couette).packing_fraction;

  const fs::path out = fs::path(dir) / "analysis";
  fs::create_directories(out);
  write_profiles(out, dir, win, prof, bins);
  write_distributions(out, dir, win, near);
  write_evolution(out, run.shear_start, density_evolution(run, bins, omega), prof.x);
  write_cell(out, run, *win.frames.back(), omega * bins.wheel_radius_m);

  Result r{dir,
           kinematic_keys(dir, win, prof, band, regime, omega, area_mean_nu(bins, prof.st.nu),
                          nu_check, contact_mean, contact_err),
           nu_check, omega};
  const fs::path h5 = out / "analysis.h5";
  write_analysis_h5(h5, r.summary, prof, near);
  const MechanicsSummary mech = analyze_mechanics(run.all, win.frames, run.props, run.config, bins,
                                                  prof.st, omega, out.string(), h5.string());
  {
    Hdf5File h = Hdf5File::open_write(h5.string());
    for (const auto& [k, v] : mech.keys) h.attr("/", k, v);
    h.close();
  }
  r.summary.insert(r.summary.end(), mech.keys.begin(), mech.keys.end());
  {
    auto f = open_out(out / "summary.toml");
    f << "# shearcell analyze: the printed keys\n";
    for (const auto& [k, v] : r.summary) f << k << " = \"" << v << "\"\n";
  }
  const double analysis_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  r.summary.emplace_back("analysis_wall_s", short_text(analysis_s));
  return r;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> analyze_run(const std::string& dir,
                                                             const AnalyzeOptions& opt) {
  return analyze_one(dir, opt).summary;
}

int run_analyze(const AnalyzeOptions& opt) {
  if (opt.dirs.empty()) throw InputError("analyze: give at least one run directory");
  if (!(opt.bin_d > 0.0)) throw InputError("--bin must be positive (in d)");
  if (opt.threads < 1) throw InputError("--threads must be at least 1");
  if (opt.dirs.size() > 1 && opt.compare_out.empty())
    throw InputError("analyze: several run directories need --compare OUT");
  if (!opt.compare_out.empty() && fs::exists(opt.compare_out) && !fs::is_empty(opt.compare_out))
    throw InputError(opt.compare_out + ": --compare is not empty");
  for (const std::string& d : opt.dirs) read_run_record(d);  // all valid before any writing
  std::vector<Result> results;
  for (const std::string& d : opt.dirs) {
    results.push_back(analyze_one(d, opt));
    if (opt.plots) {
      const auto t = std::chrono::steady_clock::now();
      if (run_plot_script("plot_analysis.py", {d + "/analysis"}) != 0)
        throw InputError("tools/plots/plot_analysis.py could not draw the figures of " + d);
      results.back().summary.emplace_back(
          "figures_wall_s",
          short_text(std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count()));
      results.back().summary.emplace_back("figures", d + "/analysis/*.png");
    }
    for (const auto& [k, v] : results.back().summary) std::cout << k << " = " << v << "\n";
    if (opt.dirs.size() > 1) std::cout << "\n";
  }
  if (!opt.compare_out.empty()) {
    fs::create_directories(opt.compare_out);
    auto f = open_out(fs::path(opt.compare_out) / "summary.csv");
    const std::vector<const char*> cols =
        keys_around_band({"nu_check", "omega_rad_s", "regime"}, {});
    f << "run";
    for (const char* c : cols) f << "," << c;
    f << "\n";
    std::vector<std::string> args = {opt.compare_out};
    for (const Result& r : results) {
      std::map<std::string, std::string> m(r.summary.begin(), r.summary.end());
      f << r.dir;
      for (const char* c : cols) f << "," << m[c];
      f << "\n";
      args.push_back(r.dir + "/analysis");
    }
    if (opt.plots && run_plot_script("plot_compare.py", args) != 0)
      throw InputError("tools/plots/plot_compare.py could not draw the comparison");
    std::cout << "compare = " << opt.compare_out << "/summary.csv\n";
  }
  return 0;
}

}  // namespace shearcell
