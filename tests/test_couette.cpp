// The paper's scene: Table II packing fractions, compression, the wheel's drag.
#include <catch2/catch.hpp>
#include <cmath>

#include "config.hpp"
#include "couette_scene.hpp"
#include "phase_plan.hpp"
#include "run_driver.hpp"
#include "scene_setup.hpp"
#include "test_support.hpp"

using namespace shearcell;

namespace {

struct Row {
  const char* file;
  double nu;
};

// Paper Table II, in table order.
const Row kTable[] = {{"nu0789", 0.789}, {"nu0791", 0.791},  {"nu0793", 0.793},  {"nu0796", 0.796},
                      {"nu0798", 0.798}, {"nu0800a", 0.800}, {"nu0800b", 0.800}, {"nu0802", 0.802},
                      {"nu0804", 0.804}, {"nu0805", 0.805},  {"nu0807a", 0.807}, {"nu0807b", 0.807},
                      {"nu0809", 0.809}, {"nu0810", 0.810},  {"nu0811", 0.811},  {"nu0819", 0.819},
                      {"nu0828", 0.828}};

// A config from TOML text, through a file in `dir`.
Config config_from_text(const test::TempDir& dir, const char* toml) {
  const std::string cfg = dir / "scene.toml";
  test::write_text(cfg, toml);
  return load_config(cfg);
}

}  // namespace

TEST_CASE("every Table II config reproduces the paper's packing fraction", "[couette]") {
  // Table II's counts are not consistent to +-0.0005 with any one annulus whose wall
  // disks add the paper's 0.0047: the best geometry (configs/README.md) misses 0.807a and
  // 0.819 by 0.00052 (the Chebyshev minimum is 0.000523). Those two rows are held to that
  // minimum, all others to +-0.0005.
  for (const Row& row : kTable) {
    const Config c =
        load_config(test::source_path(std::string("configs/paper/") + row.file + ".toml"));
    const CouetteLayout L = couette_layout(c.couette);
    INFO(row.file << ": packing fraction " << L.packing_fraction << ", table " << row.nu);
    const bool inconsistent_row =
        std::string(row.file) == "nu0807a" || std::string(row.file) == "nu0819";
    CHECK(std::fabs(L.packing_fraction - row.nu) <= (inconsistent_row ? 0.000525 : 0.0005));
    // Wall disks add the paper's 0.0047.
    CHECK(L.wall_packing_fraction == Approx(0.0047).margin(0.00005));
  }
}

TEST_CASE("check prints what a config implies and writes nothing", "[couette]") {
  test::TempDir dir;
  const std::string cfg = test::source_path("configs/paper/nu0804.toml");
  const auto r = test::run_cli({"check", cfg});
  REQUIRE(r.status == 0);
  CHECK(std::stod(test::output_value(r.out, "packing_fraction")) == Approx(0.804).margin(0.0005));
  CHECK(test::output_value(r.out, "n_small") == "2511");
  CHECK(test::output_value(r.out, "n_large") == "410");
  CHECK(test::output_value(r.out, "n_wall_inner") == "91");
  CHECK(test::output_value(r.out, "n_wall_outer") == "230");
  CHECK(std::stod(test::output_value(r.out, "contact_duration_s")) ==
        Approx(2.1765e-3).epsilon(1e-4));
  CHECK(std::stod(test::output_value(r.out, "restitution")) == Approx(0.2223).epsilon(1e-3));
  const double dt = std::stod(test::output_value(r.out, "dt_s"));
  CHECK(dt == Approx(2.1765e-3 / 50).epsilon(1e-4));
  CHECK(std::stod(test::output_value(r.out, "steps_per_rotation")) ==
        Approx(2 * M_PI / (0.1 * dt)).epsilon(1e-6));
}

TEST_CASE("during compression no disk leaves the annulus and overlaps stay small",
          "[couette][slow]") {
  const Config c = load_config(test::source_path("configs/paper/nu0804.toml"));
  Scenario sc = build_scenario(c);
  Simulation& sim = sc.sim;
  enter_phase(sim, 0, sc.plan[0]);
  enter_phase(sim, 1, sc.plan[1]);
  const double d = c.couette.small.diameter_m;
  const double inner = c.couette.wheel_radius_m;
  double worst_overlap = 0.0, worst_inner = 1.0, worst_outer = -1.0;
  while (sim.state().step < sc.plan[1].end_step) {
    sim.advance(20);
    const auto& s = sim.state().disks;
    const double outer = sim.state().walls.ring_radius_m;
    for (const std::uint32_t k : sim.mobile_ids()) {
      const double r = std::hypot(s.x[k], s.y[k]);
      worst_inner = std::min(worst_inner, r - inner);
      worst_outer = std::max(worst_outer, r - outer);
    }
    worst_overlap = std::max(worst_overlap,
                             contact_stats(sim.properties(), s, sim.listed_pairs()).max_overlap_m);
  }
  INFO("largest overlap " << worst_overlap / d << " d; closest to the wheel axis " << worst_inner
                          << " m beyond R; farthest " << worst_outer << " m beyond R_o(t)");
  CHECK(sim.state().walls.ring_radius_m == c.couette.ring_radius_m);
  CHECK(worst_inner > 0.0);  // every free disk centre stays outside the wheel
  CHECK(worst_outer < 0.0);  // and inside the ring
  // Stated bound: while the ring closes at 0.044 m/s onto a packing near jamming, no
  // overlap exceeds 3% of the small diameter (measured: 2.2%, 0.16 mm).
  CHECK(worst_overlap < 0.03 * d);
}

TEST_CASE("an approach closes the ring to its radius first, then compression to R_o", "[couette]") {
  test::TempDir dir;
  const Config c = config_from_text(dir, R"(scene = "couette"
[disks]
n_small = 200
n_large = 30
[compress]
approach_radius = 0.3
approach_duration = 0.05
duration = 0.05
[shear]
until = 0.12
)");
  Scenario sc = build_scenario(c);
  REQUIRE(sc.plan.size() == 4);
  CHECK(sc.plan[1].name == "approach");
  CHECK(sc.plan[2].name == "compress");
  const std::uint64_t a = steps_for(0.05, c.model.dt_s);
  CHECK(sc.plan[1].end_step == a);
  CHECK(sc.plan[2].end_step == a + steps_for(0.05, c.model.dt_s));
  Simulation& sim = sc.sim;
  enter_phase(sim, 0, sc.plan[0]);
  run_plan(sim, sc.plan, a / 2);
  // Halfway through the approach the ring is halfway from R_prepare to its radius, and
  // moves at the approach's speed.
  const double r_prepare = c.couette.prepare_radius_m, r_o = c.couette.ring_radius_m;
  CHECK(
      sim.state().walls.ring_radius_m ==
      Approx(r_prepare + (0.3 - r_prepare) * static_cast<double>(a / 2) / static_cast<double>(a)));
  CHECK(sim.state().walls.ring_velocity_m_s ==
        Approx((0.3 - r_prepare) / (static_cast<double>(a) * c.model.dt_s)));
  run_plan(sim, sc.plan, a + 1);
  CHECK(sim.state().phase == 2);
  CHECK(sim.state().walls.ring_velocity_m_s ==
        Approx((r_o - 0.3) / (static_cast<double>(sc.plan[2].end_step - a) * c.model.dt_s)));
  run_plan(sim, sc.plan, sc.plan[2].end_step + 1);
  CHECK(sim.state().phase == 3);
  CHECK(sim.state().walls.ring_radius_m == r_o);
  CHECK(sim.state().walls.ring_velocity_m_s == 0.0);
  // Without the approach keys the plan is the paper's three phases.
  const Config plain = load_config(test::source_path("configs/paper/nu0804.toml"));
  const PhasePlan p = couette_plan(plain.protocol, plain.couette.ring_radius_m, plain.model.dt_s);
  REQUIRE(p.size() == 3);
  CHECK(p[1].name == "compress");
  CHECK(p[1].end_step == steps_for(2.0, plain.model.dt_s));
}

TEST_CASE("a disk pressed onto the turning wheel is dragged in the wheel's direction",
          "[couette]") {
  // One small disk in an annulus one disk wide, squeezed by 0.2 mm between the wheel's
  // and the ring's wall disks once the ring has closed.
  test::TempDir dir;
  const Config c = config_from_text(dir, R"(scene = "couette"
[disks]
n_small = 1
n_large = 0
[walls]
ring_radius = 0.11021
prepare_radius = 0.125
[compress]
duration = 0.5
[shear]
omega = 0.1
until = 8.5
)");
  Scenario sc = build_scenario(c);
  Simulation& sim = sc.sim;
  enter_phase(sim, 0, sc.plan[0]);
  run_plan(sim, sc.plan, sc.plan[1].end_step + 1);  // through compression into shear
  const auto& s = sim.state().disks;
  const double theta0 = std::atan2(s.y[0], s.x[0]);
  double theta = theta0, turned = 0.0, spin_sum = 0.0;
  std::uint64_t samples = 0;
  while (sim.state().step < steps_for(8.5, c.model.dt_s)) {
    sim.advance(10);
    const double now = std::atan2(s.y[0], s.x[0]);
    turned += std::remainder(now - theta, 2 * M_PI);
    theta = now;
    spin_sum += s.spin[0];
    ++samples;
  }
  const double wheel_turned = 0.1 * (sim.state().time_s - 0.5);
  INFO("disk turned " << turned << " rad about the axis while the wheel turned " << wheel_turned
                      << "; mean spin " << spin_sum / static_cast<double>(samples) << " rad/s");
  CHECK(turned > 0.1 * wheel_turned);  // dragged counter-clockwise, with the wheel
  CHECK(turned < wheel_turned);        // but slower than the wheel's surface
  CHECK(spin_sum / static_cast<double>(samples) < 0.0);  // rolling backwards between wheel and ring
}

TEST_CASE("every config key is documented once in configs/README.md", "[couette]") {
  const std::string doc = test::read_text(test::source_path("configs/README.md"));
  for (const KeySpec& k : config_schema()) {
    const std::string cell = std::string("| `") + k.key + "` |";
    const auto first = doc.find(cell);
    INFO(k.key);
    CHECK(first != std::string::npos);
    CHECK(doc.find(cell, first + 1) == std::string::npos);
  }
}
