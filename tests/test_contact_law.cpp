// Binary collisions against the exact results of the linear model (SPEC.md §1).
#include <catch2/catch.hpp>
#include <cmath>

#include "collision_probe.hpp"
#include "contact_law.hpp"
#include "contact_time.hpp"

using namespace shearcell;

namespace {

Model paper_model(double steps_per_contact, double m_a, double m_b) {
  Model m;
  m.bottom.mu_b = 0.0;
  m.skin_m = 1e-3;
  m.dt_s = pair_timing(m.contact, m_a, m_b).contact_duration_s / steps_per_contact;
  return m;
}

struct Kind {
  const char* name;
  CollisionSetup setup;
  double m_b;  // +inf for the fixed disk
};

const double kInf = std::numeric_limits<double>::infinity();

std::vector<Kind> kinds() {
  CollisionSetup ss;
  CollisionSetup sl = ss;
  sl.diameter_b_m = 8.99e-3;
  sl.mass_b_kg = 0.490e-3;
  CollisionSetup sw = ss;
  sw.diameter_b_m = 2.5e-3;
  sw.b_fixed = true;
  return {{"small-small", ss, 0.275e-3},
          {"small-large", sl, 0.490e-3},
          {"small-on-fixed-wall-disk", sw, kInf}};
}

}  // namespace

TEST_CASE("a head-on collision returns the analytic restitution and contact duration",
          "[contact]") {
  for (const Kind& k : kinds()) {
    SECTION(k.name) {
      const Model model = paper_model(50, k.setup.mass_a_kg, k.m_b);
      const PairTiming exact = pair_timing(model.contact, k.setup.mass_a_kg, k.m_b);
      const CollisionResult r = probe_collision(k.setup, model);
      REQUIRE(r.completed);
      INFO("t_c measured " << r.contact_duration_s << " exact " << exact.contact_duration_s);
      INFO("e measured " << r.restitution << " exact " << exact.restitution);
      CHECK(std::fabs(r.contact_duration_s / exact.contact_duration_s - 1.0) < 0.005);
      CHECK(std::fabs(r.restitution / exact.restitution - 1.0) < 0.005);
    }
  }
}

TEST_CASE("collision errors shrink as the time step shrinks", "[contact]") {
  for (const Kind& k : kinds()) {
    SECTION(k.name) {
      double prev_e = 1.0, prev_t = 1.0;
      for (double spc : {10.0, 20.0, 40.0, 80.0, 160.0}) {
        const Model model = paper_model(spc, k.setup.mass_a_kg, k.m_b);
        const PairTiming exact = pair_timing(model.contact, k.setup.mass_a_kg, k.m_b);
        const CollisionResult r = probe_collision(k.setup, model);
        REQUIRE(r.completed);
        const double err_e = std::fabs(r.restitution / exact.restitution - 1.0);
        const double err_t = std::fabs(r.contact_duration_s / exact.contact_duration_s - 1.0);
        INFO("steps per contact " << spc << ": error e " << err_e << ", error t_c " << err_t);
        CHECK(err_e < prev_e);
        CHECK(err_t < prev_t);
        prev_e = err_e;
        prev_t = err_t;
      }
    }
  }
}

TEST_CASE("clamping attraction keeps the normal force repulsive and raises restitution",
          "[contact]") {
  CollisionSetup s;
  Model model = paper_model(50, s.mass_a_kg, s.mass_b_kg);
  const CollisionResult linear = probe_collision(s, model);
  model.contact.clamp_attraction = true;
  const CollisionResult clamped = probe_collision(s, model);
  REQUIRE(linear.completed);
  REQUIRE(clamped.completed);
  // Without the attractive tail the disks part with more of their speed.
  CHECK(clamped.restitution > linear.restitution * 1.05);
}

TEST_CASE("an oblique collision obeys the Coulomb cap and conserves angular momentum",
          "[contact]") {
  CollisionSetup s;
  s.impact_parameter_m = 0.5 * s.diameter_a_m;  // 30 degrees off the line of centres
  CollisionSetup grazing = s;
  grazing.impact_parameter_m = 0.9 * s.diameter_a_m;  // slides through the whole contact
  SECTION("viscous tangential force below the cap") {
    Model model = paper_model(100, s.mass_a_kg, s.mass_b_kg);
    const CollisionResult r = probe_collision(s, model);
    REQUIRE(r.completed);
    CHECK(std::fabs(r.tangential_impulse_N_s) <=
          model.contact.mu * std::fabs(r.normal_impulse_N_s));
    CHECK(std::fabs(r.tangential_impulse_N_s) > 0.0);
    // a's surface slid along +t relative to b's... a moves +x, b sits above the path:
    // the friction on a opposes a's tangential motion, and both disks spin the same way.
    CHECK(r.vt_a_after_m_s * (s.approach_speed_m_s * 0.5) > 0.0);
    CHECK(r.spin_a_after_rad_s * r.spin_b_after_rad_s > 0.0);
    CHECK(r.angular_momentum_after ==
          Approx(r.angular_momentum_before).epsilon(1e-12).margin(1e-18));
  }
  SECTION("large gamma_t reaches the Coulomb cap") {
    // Ten times the paper's gamma_t: the surfaces slide through the whole contact. The
    // normal force is kept repulsive so that |J_t| <= mu |J_n| is the sharp bound.
    Model model = paper_model(100, s.mass_a_kg, s.mass_b_kg);
    model.contact.gamma_t_kg_s = 1.5;
    model.contact.clamp_attraction = true;
    const CollisionResult r = probe_collision(grazing, model);
    REQUIRE(r.completed);
    const double ratio = std::fabs(r.tangential_impulse_N_s / r.normal_impulse_N_s);
    INFO("|J_t| / |J_n| = " << ratio);
    CHECK(ratio <= model.contact.mu * (1.0 + 1e-9));
    CHECK(ratio > 0.9 * model.contact.mu);
    CHECK(r.angular_momentum_after ==
          Approx(r.angular_momentum_before).epsilon(1e-12).margin(1e-18));
  }
}

TEST_CASE("the tangential force is viscous below the cap and equals mu |f_n| above it",
          "[contact]") {
  ContactLaw law;
  // Two touching small disks, j below i, overlapping by 0.1 mm; i slides along -x.
  const double a = 3.71e-3, gap = 2 * a - 1e-4;
  DiskKinematics j{0, 0, 0, 0, 0, a};
  PairForce slow, fast;
  REQUIRE(contact_force<false>(law, {0, gap, -1e-3, 0, 0, a}, j, slow));
  REQUIRE(contact_force<false>(law, {0, gap, -1.0, 0, 0, a}, j, fast));
  const double fn = law.k_n_N_m * 1e-4;  // no normal velocity: spring only
  CHECK(slow.fy == Approx(fn).epsilon(1e-12));
  CHECK(slow.fx == Approx(law.gamma_t_kg_s * 1e-3).epsilon(1e-12));  // opposes the slip
  CHECK(fast.fx == Approx(law.mu * fn).epsilon(1e-12));
  // i slides left over j: the friction at i's bottom points right and at j's top left,
  // so both turn counter-clockwise, each surface dragged along with the other.
  CHECK(fast.torque_i > 0.0);
  CHECK(fast.torque_j > 0.0);
  CHECK(fast.torque_i == Approx(a * law.mu * fn - 0.5e-4 * law.mu * fn).epsilon(1e-12));
}

TEST_CASE("collision errors converge at the order each integrator has", "[contact]") {
  // Convergence order = log2 of the error ratio for dt halved (t_c/50 -> t_c/100),
  // small-small. Measured: verlet 2.05 (e) and 1.99 (t_c); verlet_half 1.28 (e, its
  // first-order term not yet dominant) and 1.03 (t_c).
  const auto order = [](Integrator integrator, bool restitution) {
    CollisionSetup s;
    std::vector<double> err;
    for (double spc : {25.0, 50.0, 100.0}) {
      Model model = paper_model(spc, s.mass_a_kg, s.mass_b_kg);
      model.integrator = integrator;
      const PairTiming exact = pair_timing(model.contact, s.mass_a_kg, s.mass_b_kg);
      const CollisionResult r = probe_collision(s, model);
      err.push_back(restitution ? std::fabs(r.restitution / exact.restitution - 1.0)
                                : std::fabs(r.contact_duration_s / exact.contact_duration_s - 1.0));
    }
    return std::log2(err[1] / err[2]);
  };
  for (const bool e : {true, false}) {
    INFO((e ? "restitution" : "contact duration"));
    CHECK(order(Integrator::verlet, e) > 1.8);
    CHECK(order(Integrator::verlet_half, e) > 0.8);
    CHECK(order(Integrator::verlet_half, e) < 1.5);
  }
  // gear5: contact duration 1.8 (3.4e-5 at t_c/25, 3.8e-6 at t_c/100), restitution 0.97:
  // the dashpot force jumps at contact onset and end, which a predictor-corrector built on
  // smooth higher derivatives resolves only to first order.
  CHECK(order(Integrator::gear5, false) > 1.5);
  CHECK(order(Integrator::gear5, true) > 0.8);
  CHECK(order(Integrator::gear5, true) < 1.5);
  {}
}
