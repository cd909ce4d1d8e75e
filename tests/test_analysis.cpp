// The analysis estimators against exact answers (SPEC.md §2), and `analyze` end to end.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "frames.hpp"
#include "histogram.hpp"
#include "profile_stats.hpp"
#include "ring_profiles.hpp"
#include "separation_growth.hpp"
#include "rng.hpp"
#include "shear_band.hpp"
#include "test_support.hpp"

using namespace shearcell;
namespace fs = std::filesystem;

namespace {

RingBins paper_bins() {
  RingBins b;
  b.wheel_radius_m = 0.10049;
  b.ring_radius_m = 0.2524;
  b.d_m = 7.42e-3;
  return b;
}

struct Disks {
  std::vector<double> pos, vel, spin, radius;
  std::vector<std::uint8_t> free;
  void add(double x, double y, double vx, double vy, double s, double a, bool is_free = true) {
    pos.insert(pos.end(), {x, y});
    vel.insert(vel.end(), {vx, vy});
    spin.push_back(s);
    radius.push_back(a);
    free.push_back(is_free ? 1 : 0);
  }
  FrameInput input() const {
    return {pos.data(), vel.data(), spin.data(), radius.data(), free.data(), radius.size()};
  }
};


}  // namespace

TEST_CASE("rigid rotation gives v_theta/(Omega R) = r/R in every bin", "[analysis]") {
  const RingBins bins = paper_bins();
  const double omega = 0.37;
  Disks d;
  std::uint64_t rng = 5;
  for (std::size_t k = 0; k < bins.count(); ++k) {
    const double r = bins.wheel_radius_m + bins.centre_d(k) * bins.d_m;  // the middle of bin k
    for (int j = 0; j < 20; ++j) {
      const double phi = 2 * M_PI * uniform01(rng);
      const double x = r * std::cos(phi), y = r * std::sin(phi);
      d.add(x, y, -omega * y, omega * x, omega, 1e-3);
    }
  }
  const FrameProfile p = frame_profile(bins, d.input(), omega);
  for (std::size_t k = 0; k < bins.count(); ++k) {
    const double r = bins.wheel_radius_m + bins.centre_d(k) * bins.d_m;
    INFO("bin " << k);
    REQUIRE(p.count[k] == 20);
    CHECK(p.v_sum[k] / p.count[k] == Approx(r / bins.wheel_radius_m).epsilon(1e-12));
    // S d/(Omega D) of a disk spinning at Omega: d / (2R).
    CHECK(p.s_sum[k] / p.count[k] == Approx(bins.d_m / (2 * bins.wheel_radius_m)).epsilon(1e-12));
  }
}

TEST_CASE(
    "disks on a known ring give the known packing fraction, and a straddling disk adds "
    "exactly its area",
    "[analysis]") {
  const RingBins bins = paper_bins();
  // 40 disks of radius d/4 centred in the middle of bin 3: nu = 40 pi a^2 / bin area.
  Disks ring;
  const double a = bins.d_m / 4, rc = bins.wheel_radius_m + 3.5 * bins.d_m;
  for (int j = 0; j < 40; ++j)
    ring.add(rc * std::cos(j * M_PI / 20), rc * std::sin(j * M_PI / 20), 0, 0, 0, a);
  const FrameProfile p = frame_profile(bins, ring.input(), 1.0);
  CHECK(p.nu[3] == Approx(40 * M_PI * a * a / bins.area_m2(3)).epsilon(1e-12));
  for (std::size_t k = 0; k < bins.count(); ++k)
    if (k != 3) CHECK(p.nu[k] == 0.0);
  // One disk centred on the edge between bins 5 and 6: the two parts add up to its area.
  Disks one;
  const double edge = bins.inner_m(6), big = 0.6 * bins.d_m;
  one.add(edge * std::cos(1.0), edge * std::sin(1.0), 0, 0, 0, big);
  const FrameProfile q = frame_profile(bins, one.input(), 1.0);
  const double in5 = q.nu[5] * bins.area_m2(5), in6 = q.nu[6] * bins.area_m2(6);
  CHECK(in5 > 0.45 * M_PI * big * big);
  CHECK(in6 > 0.45 * M_PI * big * big);
  CHECK(in5 + in6 == Approx(M_PI * big * big).epsilon(1e-12));
  // Its centre-binned kinematics go to one bin only; a wall disk counts in nu only.
  CHECK(q.count[6] + q.count[5] == 1);
  Disks wall;
  wall.add(bins.wheel_radius_m, 0, 0, 0, 0, 1.25e-3, false);
  const FrameProfile w = frame_profile(bins, wall.input(), 1.0);
  CHECK(w.count[0] == 0);
  // A wheel disk centred on r = R: a little more than half of it is outside the wheel (the
  // wheel is convex), by the sliver a^3/(3R) between its tangent and its rim.
  const double inside = w.nu[0] * bins.area_m2(0), a_w = 1.25e-3;
  CHECK(inside - 0.5 * M_PI * a_w * a_w ==
        Approx(a_w * a_w * a_w / (3 * bins.wheel_radius_m)).epsilon(0.01));
}

TEST_CASE("a sample from a known distribution gives its histogram within the sampling error",
          "[analysis]") {
  Histogram h(-1.0, 1.0, 20);
  std::uint64_t rng = 11;
  const int n = 200000;
  for (int k = 0; k < n; ++k) h.add(3.0 * uniform01(rng) - 1.5);  // uniform on [-1.5, 1.5)
  CHECK(h.outside == Approx(n / 3.0).margin(5 * std::sqrt(n * (1.0 / 3) * (2.0 / 3))));
  for (std::size_t k = 0; k < 20; ++k) {
    // Expected density 1/3; the count's binomial error in density units.
    const double p = 0.1 / 3.0, sigma = std::sqrt(n * p * (1 - p)) / (n * h.width());
    CHECK(std::fabs(h.density(k) - 1.0 / 3.0) < 4 * sigma);
  }
  Histogram2D j(0, 1, 10, 0, 1, 10);
  for (int k = 0; k < 1000; ++k) j.add(uniform01(rng), uniform01(rng));
  double integral = 0;
  for (std::size_t a = 0; a < 10; ++a)
    for (std::size_t b = 0; b < 10; ++b) integral += j.density(a, b) * 0.01;
  CHECK(integral == Approx(1.0).epsilon(1e-12));
}

TEST_CASE(
    "the fit returns v0 and lambda of a noisy exponential; the band widths their "
    "stated rules",
    "[analysis]") {
  std::vector<double> x, v, err;
  std::uint64_t rng = 3;
  const double v0 = 0.8, lambda = 1.3;
  for (int k = 0; k < 14; ++k) {
    x.push_back(0.5 + k);
    const double exact = v0 * std::exp(-x.back() / lambda);
    const double e = 0.03 * exact;  // 3 % errors, as block averages give
    // Gaussian noise from two uniforms (Box-Muller).
    const double u1 = uniform01(rng) + 1e-12, u2 = uniform01(rng);
    v.push_back(exact + e * std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2));
    err.push_back(e);
  }
  const ExpFit fit = fit_exponential_decay(x, v, err);
  REQUIRE(fit.ok);
  CHECK(std::fabs(fit.v0 - v0) < 4 * fit.v0_err);
  CHECK(std::fabs(fit.lambda - lambda) < 4 * fit.lambda_err);
  CHECK(fit.lambda_err < 0.05);
  CHECK(fit.points == 6);  // x = 0.5 .. 5.5: v >= 1e-2 v(first bin) ends it at 5.5
  // Noise-free: the 1 % level of v0 is reached at lambda ln 100, exactly (ln v is linear).
  std::vector<double> clean, none(14, 0.0);
  for (double xi : x) clean.push_back(v0 * std::exp(-xi / lambda));
  CHECK(band_width_velocity(x, clean, none, v0) == Approx(lambda * std::log(100.0)).epsilon(1e-9));
  // A dilated band 4 d wide, then a plateau at 0.82 from the wheel to the ring.
  std::vector<double> nu;
  for (double xi : x) nu.push_back(xi < 4 ? 0.70 : 0.82);
  double plateau = 0;
  const double bw = band_width_density(x, nu, 14.0, 0.02, &plateau);
  CHECK(plateau == Approx(0.82));
  // Smoothed over 3 bins: 0.74 at x = 3.5, 0.78 at 4.5, 0.82 at 5.5; 0.80 is reached halfway.
  CHECK(bw == Approx(5.0).epsilon(1e-12));
}

TEST_CASE("the regime criterion classifies three cases", "[analysis]") {
  CHECK(classify_regime({0.02, 0.0, 0.01, -1}).regime == "sub-critical");
  CHECK(classify_regime({0.8, 0.9, 0.85, 6.0}).regime == "shear flow");
  CHECK(classify_regime({0.95, 0.9, 0.9, 1.2}).regime == "blocked");
}

TEST_CASE("block averages: the error of correlated frames is larger than the naive one",
          "[analysis]") {
  // A slowly drifting series: neighbouring frames are correlated.
  std::vector<double> s;
  for (int k = 0; k < 100; ++k) s.push_back(k < 50 ? 1.0 : 2.0);
  double mean = 0, err = 0;
  block_mean(s, 10, mean, err);
  CHECK(mean == Approx(1.5));
  const double naive = 0.5 / std::sqrt(99.0);
  CHECK(err > 2 * naive);
}

TEST_CASE("analyze writes the profiles, distributions and figures of a real run", "[analysis]") {
  test::TempDir dir;
  const std::string run = dir / "run";
  REQUIRE(test::run_cli({"run", test::source_path("tests/data/small_cell.toml"), "--out", run,
                         "--until", "2.0"})
              .status == 0);
  const auto r = test::run_cli({"analyze", run, "--window", "1.2:2"});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  // nu(x) integrates back to the global packing fraction of `check` (the paper's half-area
  // rule for wall disks differs from the exact split by the walls' curvature, ~1e-4).
  const double nu = std::stod(test::output_value(r.out, "nu_mean"));
  const double nu_check = std::stod(test::output_value(r.out, "nu_check"));
  CHECK(std::fabs(nu - nu_check) < 2e-4);
  CHECK(test::output_value(r.out, "frames") == "8");
  CHECK(!test::output_value(r.out, "regime").empty());
  CHECK(!test::output_value(r.out, "lambda_d").empty());
  const std::string prof = test::read_text(run + "/analysis/profiles.csv");
  CHECK(prof.find("x_d,nu,nu_err,v_theta_norm,v_theta_norm_err,spin_norm,spin_norm_err,count") !=
        std::string::npos);
  CHECK(prof.find("v_theta_norm = v_theta/(Omega R)") != std::string::npos);
  CHECK(
      test::read_text(run + "/analysis/distributions.csv").find("quantity,lo,hi,lo2,hi2,density") !=
      std::string::npos);
  CHECK(fs::file_size(run + "/analysis/analysis.h5") > 1000);
  CHECK(test::read_text(run + "/analysis/summary.toml").find("regime = ") != std::string::npos);
  for (const char* png :
       {"density", "velocity", "spin", "distributions", "joint", "density_evolution", "cell",
        "stress", "wall_torque"}) {
    INFO(png);
    const auto [w, h] = test::png_size(run + "/analysis/" + png + ".png");
    CHECK(w >= 700);
    CHECK(h >= 500);
  }
  // Several runs: one summary table.
  const auto c = test::run_cli(
      {"analyze", run, run, "--compare", dir / "cmp", "--window", "1.2:2", "--no-plots"});
  CHECK(c.status == 0);
  CHECK(test::read_text(dir / "cmp/summary.csv").rfind("run,nu_check,omega_rad_s,regime,v0", 0) ==
        0);
  // Bad input: exit 2, nothing written.
  CHECK(test::run_cli({"analyze", run, "--window", "5"}).status == 2);
  CHECK(test::run_cli({"analyze", dir / "nope"}).status == 2);
  CHECK(!fs::exists(dir / "nope"));
}

namespace shearcell {

TEST_CASE("growth rate: a pure exponential gives its rate exactly", "[analysis]") {
  std::vector<double> t, s;
  for (int k = 0; k < 60; ++k) t.push_back(0.05 * k), s.push_back(1e-12 * std::exp(17.0 * 0.05 * k));
  const GrowthFit f = fit_separation_growth(t, s);
  REQUIRE(f.fitted);
  CHECK(f.rate_per_s == Approx(17.0).epsilon(1e-9));
  CHECK(f.rate_err_per_s < 1e-6);
  CHECK(f.t_begin_s == 0.0);
  CHECK(!f.saturated);  // still growing at the last frame
}

TEST_CASE("growth rate: of a fast transient and a slower steady growth, the steady one",
          "[analysis]") {
  // 80 1/s for 0.2 s (4 intervals), then 10 1/s for 1.5 s, then saturation at 1e-2.
  std::vector<double> t, s;
  double ln_s = std::log(1e-12);
  for (int k = 0; k <= 60; ++k) {
    const double tk = 0.05 * k;
    t.push_back(tk);
    s.push_back(std::min(std::exp(ln_s), 1e-2));
    ln_s += 0.05 * (tk < 0.2 - 1e-9 ? 80.0 : 10.0);
  }
  const GrowthFit f = fit_separation_growth(t, s);
  REQUIRE(f.fitted);
  INFO("fit " << f.t_begin_s << " .. " << f.t_end_s << ": " << f.rate_per_s);
  CHECK(f.rate_per_s == Approx(10.0).epsilon(1e-6));
  CHECK(f.t_begin_s == Approx(0.2));
  // The old rule (first positive s to s_max/100) mixed the two: about 15 1/s here.
  const std::vector<double> r = local_growth_rates(t, s);
  CHECK(r[0] == Approx(80.0));
  CHECK(r[10] == Approx(10.0));
}

TEST_CASE("growth rate: a saturating curve gives its rate and its saturation time",
          "[analysis]") {
  // s = s_sat / (1 + (s_sat/s0 − 1) e^{−λt}): logistic, rate λ while s ≪ s_sat.
  const double lambda = 25.0, s0 = 1e-12, sat = 1.0;
  std::vector<double> t, s;
  for (int k = 0; k <= 200; ++k) {
    const double tk = 0.01 * k;
    t.push_back(tk);
    s.push_back(sat / (1.0 + (sat / s0 - 1.0) * std::exp(-lambda * tk)));
  }
  const GrowthFit f = fit_separation_growth(t, s);
  REQUIRE(f.fitted);
  CHECK(f.rate_per_s == Approx(lambda).epsilon(1e-3));
  REQUIRE(f.saturated);
  // s reaches s_max/2 where e^{−λt} (s_sat/s0 − 1) = 1: t = ln(1e12 − 1)/λ = 1.105 s.
  CHECK(f.saturation_time_s == Approx(std::log(sat / s0 - 1.0) / lambda).margin(0.011));
}

}  // namespace shearcell
