// `analyze` end to end on a synthetic run directory (issue 29): a real run's directory whose
// frames are replaced, through the project's own frame writer, by disks placed on known
// circles with a known velocity field, so that every profile, the distributions, the fit,
// the band width, the bottom's torque, the kinetic stress and the regime are known exactly.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <utility>

#include "checkpoint.hpp"
#include "config.hpp"
#include "contacts.hpp"
#include "frames.hpp"
#include "test_support.hpp"
#include "wall_reactions.hpp"

using namespace shearcell;
namespace fs = std::filesystem;

namespace {

// The field: the free disks on ten circles, disk k of circle b at x = 2b + 0.9 small
// diameters from the wheel (inside radial bin b of 2 d, touching no other disk nor a wall),
// moving tangentially at v_theta = Omega R A exp(-x/lambda) (1 + eps) in the first half of
// the frames and (1 - eps) in the second, spinning at s_norm Omega 2R/d.
struct Field {
  double amplitude, lambda_d;
  double eps = 0.15, s_norm = -0.31;
};

constexpr double kOmega = 0.1, kWheel = 0.10049, kD = 7.42e-3, kRing = 0.2524;
constexpr std::size_t kCircles = 10, kFrames = 20;

double circle_x_d(std::size_t b) {
  return 2.0 * static_cast<double>(b) + 0.9;
}
double field_v_norm(const Field& f, double x_d) {
  return f.amplitude * std::exp(-x_d / f.lambda_d);
}

// A run of the small cell's disks in the paper's annulus, its shear just begun.
std::string base_run(const test::TempDir& dir) {
  const std::string run = dir / "run";
  const auto r = test::run_cli({"run", test::source_path("tests/data/small_cell.toml"), "--out",
                                run, "--set", "walls.ring_radius=0.2524", "--set",
                                "walls.prepare_radius=0.26", "--until", "1.05"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  return run;
}

Checkpoint last_checkpoint(const std::string& run) {
  std::string last;
  for (const auto& e : fs::directory_iterator(run + "/checkpoints"))
    if (e.path().extension() == ".h5") last = std::max(last, e.path().string());
  REQUIRE(!last.empty());
  return read_checkpoint(last);
}

// Write the field's frames over the run's (t = 2.0, 2.1, ... s), each with the wall values
// the project's estimator gives for it.
void write_field(const std::string& run, const Checkpoint& ck, const Field& f) {
  fs::remove_all(run + "/frames");
  fs::create_directories(run + "/frames");
  State st = ck.state;
  const DiskProperties& p = ck.props;
  std::vector<std::uint32_t> free;
  for (std::uint32_t k = 0; k < p.size(); ++k)
    if (p.kind[k] == DiskKind::free) free.push_back(k);
  REQUIRE(free.size() % kCircles == 0);
  const std::size_t per = free.size() / kCircles;
  const Config c = load_config(run + "/config.toml");
  FrameSegment seg(run + "/frames", 100000, p.size());
  for (std::size_t t = 0; t < kFrames; ++t) {
    const double factor = t < kFrames / 2 ? 1.0 + f.eps : 1.0 - f.eps;
    for (std::size_t n = 0; n < free.size(); ++n) {
      const std::size_t b = n / per, k = free[n];
      const double x_d = circle_x_d(b), r = kWheel + x_d * kD;
      const double phi = 2.0 * M_PI * static_cast<double>(n % per) / static_cast<double>(per);
      const double v = kOmega * kWheel * field_v_norm(f, x_d) * factor;
      st.disks.x[k] = r * std::cos(phi), st.disks.y[k] = r * std::sin(phi);
      st.disks.vx[k] = -v * std::sin(phi), st.disks.vy[k] = v * std::cos(phi);
      st.disks.spin[k] = f.s_norm * kOmega * 2.0 * kWheel / kD;
    }
    st.step = 100000 + 2500 * t;
    st.time_s = 2.0 + 0.1 * static_cast<double>(t);
    const DiskView view = DiskView::of(st.disks, p);
    const WallReactions w =
        wall_reactions(find_contacts(c.model.contact, view), view, c.model.bottom, kWheel, kRing);
    seg.append(st, 0, mechanics_row(w, st.walls));
  }
  seg.close();
}

test::CliResult analyze(const std::string& run) {
  const auto r = test::run_cli({"analyze", run, "--window", "2:4", "--bin", "2", "--no-plots"});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  return r;
}

double value(const test::CliResult& r, const char* key) {
  const std::string v = test::output_value(r.out, key);
  INFO(key);
  REQUIRE(!v.empty());
  return std::stod(v);
}

// The rows of a CSV file below its comments and its header; a cell that is not a number
// (a name, or empty) reads as NaN.
std::vector<std::vector<double>> csv_rows(const std::string& path) {
  std::istringstream in(test::read_text(path));
  std::vector<std::vector<double>> rows;
  bool header = true;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (std::exchange(header, false)) continue;
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      row.push_back(!cell.empty() && *end == '\0' ? v : std::nan(""));
    }
    if (line.back() == ',') row.push_back(std::nan(""));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST_CASE("analyze on frames of a known field gives its profiles, fit, band, torque and regime",
          "[analysis]") {
  test::TempDir dir;
  const std::string run = base_run(dir);
  const Checkpoint ck = last_checkpoint(run);
  const DiskProperties& p = ck.props;
  const Config c = load_config(run + "/config.toml");
  REQUIRE(c.couette.wheel_radius_m == kWheel);
  REQUIRE(c.couette.ring_radius_m == kRing);
  REQUIRE(c.couette.small.diameter_m == kD);
  REQUIRE(c.protocol.shear_omega_rad_s == kOmega);

  const Field flow{0.9, 3.0};
  write_field(run, ck, flow);
  const auto r = analyze(run);
  CHECK(test::output_value(r.out, "regime") == "shear flow");
  CHECK(value(r, "frames") == kFrames);
  CHECK(value(r, "wheel_contact_fraction") == 0.0);
  CHECK(value(r, "z_mean") == 0.0);
  CHECK(value(r, "wheel_torque_Nm") == 0.0);

  // Profiles: each circle's bin holds its disks' exact area, speed and spin; the block
  // error of 10 blocks, five at (1 + eps) and five at (1 - eps), is eps v / 3.
  std::vector<double> area_of(kCircles, 0.0), mass_of(kCircles, 0.0);
  std::vector<std::vector<double>> masses(kCircles);
  std::size_t n = 0;
  double bottom = 0.0;
  for (std::uint32_t k = 0; k < p.size(); ++k) {
    if (p.kind[k] != DiskKind::free) continue;
    const std::size_t b = n++ / (580 / kCircles);
    area_of[b] += M_PI * p.radius_m[k] * p.radius_m[k];
    masses[b].push_back(p.mass_kg[k]);
    bottom -=
        (kWheel + circle_x_d(b) * kD) * c.model.bottom.mu_b * p.mass_kg[k] * c.model.bottom.g_m_s2;
  }
  const auto prof = csv_rows(run + "/analysis/profiles.csv");
  REQUIRE(prof.size() == 11);  // 20.47 d in bins of 2 d
  for (std::size_t b = 0; b < kCircles; ++b) {
    INFO("bin " << b);
    const double inner = kWheel + 2.0 * static_cast<double>(b) * kD, outer = inner + 2.0 * kD;
    const double v = field_v_norm(flow, circle_x_d(b));
    CHECK(prof[b][0] == Approx(circle_x_d(b) + 0.1).epsilon(1e-12));
    if (b > 0)
      CHECK(prof[b][1] ==
            Approx(area_of[b] / (M_PI * (outer * outer - inner * inner))).epsilon(1e-5));
    CHECK(prof[b][3] == Approx(v).epsilon(1e-5));
    CHECK(prof[b][4] == Approx(flow.eps * v / 3.0).epsilon(1e-5));
    CHECK(prof[b][5] == Approx(flow.s_norm).epsilon(1e-5));
    CHECK(prof[b][6] == Approx(0.0).margin(1e-12));
  }
  CHECK(prof[10][7] == 0.0);  // no disk centred in the last bin

  // The fit: ln v is exactly linear over the bins from x = 1 down to 1e-2 of the first
  // (bins 0..6), v0 = A exp(0.1/lambda) at x = 0, with the equal weights' covariance.
  const double v0 = flow.amplitude * std::exp(0.1 / flow.lambda_d);
  CHECK(value(r, "v0") == Approx(v0).epsilon(1e-5));
  CHECK(value(r, "lambda_d") == Approx(flow.lambda_d).epsilon(1e-5));
  CHECK(test::output_value(r.out, "fit_range_d") == "1:13");
  double sx = 0, sxx = 0;
  for (int b = 0; b < 7; ++b) sx += 2 * b + 1, sxx += (2 * b + 1) * (2 * b + 1);
  const double sig = flow.eps / 3.0, var_a = sig * sig * sxx / (7 * sxx - sx * sx);
  const double var_b = sig * sig * 7 / (7 * sxx - sx * sx);
  CHECK(value(r, "v0_err") == Approx(v0 * std::sqrt(var_a)).epsilon(1e-4));
  CHECK(value(r, "lambda_d_err") ==
        Approx(std::sqrt(var_b) * flow.lambda_d * flow.lambda_d).epsilon(1e-4));
  CHECK(value(r, "fit_chi2_dof") < 1e-12);
  // The band ends where v = 1e-2 v0: x = lambda ln 100, between the bins at 13 and 15.
  CHECK(value(r, "band_width_velocity_d") == Approx(flow.lambda_d * std::log(100.0)).epsilon(1e-5));
  CHECK(value(r, "first_bin_v_theta_norm") == Approx(field_v_norm(flow, 0.9)).epsilon(1e-5));

  // The bottom: every disk slides faster than v_reg, so each bears mu_b m g against its motion.
  CHECK(value(r, "bottom_torque_Nm") == Approx(bottom).epsilon(1e-5));

  // The kinetic stress about each bin's mean rotation omega_b = <v> / r_centre: a disk at r
  // moves at V (1 +- eps) against omega_b r = V r / r_centre, so sigma_tt = sum m V^2
  // ((1 - r/r_centre)^2 + eps^2) / area; radial velocities are 0, so sigma_rr = sigma_rt = 0.
  const auto stress = csv_rows(run + "/analysis/stress.csv");
  REQUIRE(stress.size() == 11);
  for (std::size_t b = 0; b < kCircles; ++b) {
    INFO("bin " << b);
    const double inner = kWheel + 2.0 * static_cast<double>(b) * kD, outer = inner + 2.0 * kD;
    const double centre = 0.5 * (inner + outer), rho = (kWheel + circle_x_d(b) * kD) / centre;
    const double speed = kOmega * kWheel * field_v_norm(flow, circle_x_d(b));
    double tt = 0.0;
    for (const double m : masses[b])
      tt += m * speed * speed * ((1 - rho) * (1 - rho) + flow.eps * flow.eps);
    tt /= M_PI * (outer * outer - inner * inner);
    CHECK(stress[b][1] == Approx(0.0).margin(1e-20));
    CHECK(stress[b][3] == Approx(tt).epsilon(1e-5));
    CHECK(stress[b][5] == Approx(0.0).margin(1e-20));
  }

  // The distributions of the first layer (0 < x < 1: circle 0): half the samples at each of
  // the two speeds, all at one spin, each in the histogram bin that holds it.
  const auto dist = csv_rows(run + "/analysis/distributions.csv");
  const double slow = field_v_norm(flow, 0.9) * (1 - flow.eps),
               fast = field_v_norm(flow, 0.9) * (1 + flow.eps);
  int v_bins = 0, s_bins = 0;
  for (std::size_t i = 0; i < dist.size() && i < 120; ++i) {
    const auto& row = dist[i];  // (quantity), lo, hi, , , density
    const double lo = row[1], hi = row[2], density = row.back();
    const bool spin = i >= 60;
    const bool holds = spin ? (lo <= flow.s_norm && flow.s_norm < hi)
                            : ((lo <= slow && slow < hi) || (lo <= fast && fast < hi));
    INFO((spin ? "spin " : "v ") << lo << ".." << hi);
    if (holds) {
      (spin ? s_bins : v_bins) += 1;
      CHECK(density * (hi - lo) == Approx(spin ? 1.0 : 0.5).epsilon(1e-5));
    } else {
      CHECK(density == 0.0);
    }
  }
  CHECK(v_bins == 2);
  CHECK(s_bins == 1);

  // The other regimes, by construction: the first layer under 5 % of the wheel's speed;
  // a band of 1 + lambda ln 100 < 2 d (no fit: the second bin is already under 1e-2).
  write_field(run, ck, Field{0.02, 3.0});
  const auto sub = analyze(run);
  CHECK(test::output_value(sub.out, "regime") == "sub-critical");
  const Field thin{0.6 * std::exp(0.9 / 0.15), 0.15};  // 0.6 Omega R at the first circle
  write_field(run, ck, thin);
  const auto blocked = analyze(run);
  CHECK(test::output_value(blocked.out, "regime") == "blocked");
  CHECK(value(blocked, "band_width_velocity_d") ==
        Approx(1.0 + thin.lambda_d * std::log(100.0)).epsilon(1e-5));
}
