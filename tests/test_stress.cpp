// The stress estimator (contact_stress.hpp) against exact answers: one contact, a
// compressed hexagonal lattice, a rigid rotation, a ring of disks in contact.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "contact_stress.hpp"
#include "wall_reactions.hpp"

namespace shearcell {
namespace {

const double kPi = std::acos(-1.0);

// Free disks of one size, laid out by the test.
struct Disks {
  std::vector<double> x, y, vx, vy, spin, radius, mass;
  std::vector<DiskKind> kind;
  void add(double px, double py, double r, double m = 1e-3) {
    x.push_back(px), y.push_back(py), vx.push_back(0), vy.push_back(0), spin.push_back(0);
    radius.push_back(r), mass.push_back(m), kind.push_back(DiskKind::free);
  }
  DiskView view() const {
    DiskView v;
    v.n = x.size();
    v.x = x.data(), v.y = y.data(), v.vx = vx.data(), v.vy = vy.data(), v.spin = spin.data();
    v.radius = radius.data(), v.mass = mass.data(), v.kind = kind.data();
    return v;
  }
};

ContactLaw elastic() {
  ContactLaw law;
  law.gamma_n_kg_s = 0.0;
  law.gamma_t_kg_s = 0.0;
  return law;
}

BottomFriction no_bottom() {
  BottomFriction b;
  b.mu_b = 0.0;
  return b;
}

}  // namespace

TEST_CASE("one contact: f ⊗ b over the bin's area, and its moment across the circle", "[stress]") {
  // Disk 1 inside, disk 0 outside, on the x axis; 0 slides past 1 so that a tangential
  // force acts.
  Disks d;
  d.add(0.104, 0.0, 0.003);
  d.add(0.099, 0.0, 0.003);
  d.vy[0] = -0.01;  // 0 moves down past 1: friction pushes 0 up (+y, +θ at x > 0)
  ContactLaw law;
  const std::vector<Contact> c = find_contacts(law, d.view());
  REQUIRE(c.size() == 1);
  const double fx = c[0].f.fx, fy = c[0].f.fy, b = 0.005;  // force on 0, branch 1 → 0
  REQUIRE(fx > 0.0);
  REQUIRE(fy > 0.0);
  const RadialBins bins{0.09, 0.02, 1};
  const FrameStress s = frame_stress(bins, c, d.view(), no_bottom(), {0.0});
  const double area = kPi * (0.11 * 0.11 - 0.09 * 0.09);
  // On the x axis r̂ = x̂, θ̂ = ŷ: σ_rr = f_x b / A, σ_θr = f_y b / A, b_θ = 0.
  CHECK(s.rr[0] == Approx(fx * b / area).epsilon(1e-14));
  CHECK(s.rt[0] == Approx(fy * b / area).epsilon(1e-14));
  CHECK(s.tt[0] == 0.0);
  CHECK(s.tr[0] == 0.0);
  CHECK(std::isnan(s.torque[0]));  // one bin: no circle between bins
  CHECK(c[0].cx == Approx(0.104 - (0.003 - 0.5 * c[0].f.overlap_m)).epsilon(1e-14));
  CHECK(s.contacts[0] == 2.0);
  CHECK(s.free_disks[0] == 2.0);
  // Split between two bins at r = 0.103: 1/5 of the branch (0.099 .. 0.104) in the outer one.
  const RadialBins two{0.093, 0.01, 2};
  const FrameStress t = frame_stress(two, c, d.view(), no_bottom(), {0.0, 0.0});
  CHECK(t.rr[0] * two.area(0) == Approx(0.8 * fx * b).epsilon(1e-12));
  CHECK(t.rr[1] * two.area(1) == Approx(0.2 * fx * b).epsilon(1e-12));
  // The circle between them, r = 0.103, has disk 1 inside and disk 0 outside: the torque on
  // the outside is c × f on 0 (both at rest: no kinetic part).
  CHECK(t.torque[0] == Approx(c[0].cx * fy - c[0].cy * fx).epsilon(1e-14));
}

TEST_CASE("a compressed hexagonal lattice carries the isotropic stress sqrt(3) f / a",
          "[stress]") {
  // Spacing a < 2r: every bond carries f = k (2r − a), and per disk (area √3/2 a²) three
  // bonds of three directions, Σ n ⊗ n = 3/2 I: σ = (3/2 f a) / (√3/2 a²) I = √3 f/a I.
  const double r = 0.0037, a = 0.0073;
  const ContactLaw law = elastic();
  const double f = law.k_n_N_m * (2 * r - a);
  Disks d;
  const int n = 70;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      const double x = a * (i + 0.5 * j), y = a * (std::sqrt(3.0) / 2.0) * j;
      if (std::hypot(x, y) < n * a * 0.45) d.add(x, y, r);
    }
  const std::vector<Contact> c = find_contacts(law, d.view());
  const RadialBins bins{0.05, 0.04, 4};  // 0.05 .. 0.21 m, inside the lattice (0.23 m)
  const FrameStress s = frame_stress(bins, c, d.view(), no_bottom(), std::vector<double>(4, 0.0));
  const double p = std::sqrt(3.0) * f / a;
  // Each annulus (5 to 6 spacings wide) samples the lattice's bonds discretely, a few
  // per cent; over all four the area-weighted mean is isotropic to a few parts in 1e3.
  double rr = 0.0, tt = 0.0, area = 0.0;
  for (std::size_t k = 0; k < bins.count; ++k) {
    INFO("bin " << k);
    CHECK(s.rr[k] == Approx(p).epsilon(0.03));
    CHECK(s.tt[k] == Approx(p).epsilon(0.03));
    rr += s.rr[k] * bins.area(k), tt += s.tt[k] * bins.area(k), area += bins.area(k);
    CHECK(std::fabs(s.rt[k]) < 1e-3 * p);
    CHECK(std::fabs(s.tr[k]) < 1e-3 * p);
    CHECK(s.contacts[k] / s.free_disks[k] == Approx(6.0).epsilon(0.01));  // z = 6
  }
  INFO("area-weighted means: rr " << rr / area << ", tt " << tt / area << ", exact " << p);
  CHECK(rr / area == Approx(p).epsilon(0.005));
  CHECK(tt / area == Approx(p).epsilon(0.005));
  // The trace does not depend on the basis: in one bin holding the whole lattice it is
  // Σ f·b over every bond, to rounding.
  const RadialBins all{0.0, 0.3, 1};
  const FrameStress whole = frame_stress(all, c, d.view(), no_bottom(), {0.0});
  double expected = 0.0;
  for (const Contact& q : c)
    expected += q.f.fx * (d.x[q.i] - d.x[q.j]) + q.f.fy * (d.y[q.i] - d.y[q.j]);
  CHECK((whole.rr[0] + whole.tt[0]) * all.area(0) == Approx(expected).epsilon(1e-12));
}

TEST_CASE("a rigid rotation has no kinetic stress and no torque", "[stress]") {
  Disks d;
  const double omega = 3.0;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) {
      const double x = -0.1 + 0.01 * i, y = -0.1 + 0.01 * j;
      d.add(x, y, 0.003);  // 1 cm apart: no contact
      d.vx.back() = -omega * y, d.vy.back() = omega * x, d.spin.back() = omega;
    }
  const std::vector<Contact> c = find_contacts(ContactLaw{}, d.view());
  REQUIRE(c.empty());
  const RadialBins bins{0.02, 0.02, 4};
  const FrameStress s = frame_stress(bins, c, d.view(), no_bottom(), std::vector<double>(4, omega));
  for (std::size_t k = 0; k < bins.count; ++k) {
    INFO("bin " << k);
    REQUIRE(s.free_disks[k] > 10);
    CHECK(std::fabs(s.kin_rr[k]) < 1e-25);
    CHECK(std::fabs(s.kin_tt[k]) < 1e-25);
    CHECK(std::fabs(s.kin_rt[k]) < 1e-25);
    if (k + 1 < bins.count) CHECK(std::fabs(s.torque[k]) < 1e-25);
  }
  // About a mean of half the rate, the same disks do carry kinetic stress.
  const FrameStress half =
      frame_stress(bins, c, d.view(), no_bottom(), std::vector<double>(4, 0.5 * omega));
  CHECK(half.kin_tt[2] > 0.0);
}

TEST_CASE("a compressed ring of disks carries hoop stress only", "[stress]") {
  // N disks on a circle of radius ρ, neighbours' chords shorter than 2r: each contact
  // pushes along its chord, which is tangent to the circle of its midpoint: σ_θθ A = N f c,
  // σ_rr = σ_rθ = 0 (c the chord).
  const int n = 90;
  const double rho = 0.1, chord = 2 * rho * std::sin(kPi / n), r = 0.5 * chord * 1.001;
  Disks d;
  for (int k = 0; k < n; ++k) d.add(rho * std::cos(2 * kPi * k / n), rho * std::sin(2 * kPi * k / n), r);
  const ContactLaw law = elastic();
  const std::vector<Contact> c = find_contacts(law, d.view());
  REQUIRE(c.size() == static_cast<std::size_t>(n));
  const double f = law.k_n_N_m * (2 * r - chord);
  const RadialBins bins{0.085, 0.02, 2};  // the circle between the bins, 0.105, outside them all
  const FrameStress s = frame_stress(bins, c, d.view(), no_bottom(), {0.0, 0.0});
  const double area = bins.area(0);
  CHECK(s.tt[0] * area == Approx(n * f * chord).epsilon(1e-9));
  CHECK(std::fabs(s.rr[0]) * area < 1e-12 * n * f * chord);
  CHECK(std::fabs(s.rt[0]) * area < 1e-12 * n * f * chord);
  CHECK(s.contacts[0] / s.free_disks[0] == 2.0);
  CHECK(s.torque[0] == 0.0);  // no contact crosses the circle
}

}  // namespace shearcell
