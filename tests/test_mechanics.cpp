// The cell as a rheometer: the walls' reactions against the engine's own forces (Newton's
// third law, the angular-momentum balance of the integrator), their bits on any thread
// count, and the torque-limited wheel.
#include <catch2/catch.hpp>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "engine_fixtures.hpp"
#include "frames.hpp"
#include "hdf5_file.hpp"
#include "state_hash.hpp"
#include "wall_reactions.hpp"
#include "wheel_drive.hpp"

namespace shearcell {
namespace {

// The engine's forces of `sim`'s current state, at the state's own velocities: what a
// fresh Simulation of it computes first (the fast kernels, the plan's widest set).
DiskState engine_forces_of(const Simulation& sim) {
  Simulation fresh(sim.model(), sim.properties(), sim.wall_geometry(), sim.state());
  fresh.compute_initial_forces();
  return fresh.state().disks;
}

struct Totals {
  long double fx = 0, fy = 0, torque = 0, scale = 0;  // scale: Σ |x × F| + |τ|, for rounding
};

// The free disks' total force and torque about the axis, Σ (x × F + τ), from per-disk forces
// `fx`, `fy`, `torque` (less the bottom friction when `less_bottom`).
Totals free_totals(const Simulation& sim, const DiskState& forces, bool less_bottom) {
  const DiskState& s = sim.state().disks;
  const DiskView view = DiskView::of(s, sim.properties());
  Totals t;
  for (const std::uint32_t k : sim.mobile_ids()) {
    double bx = 0, by = 0;
    if (less_bottom) bottom_force_on(sim.model().bottom, view, k, bx, by);
    const long double fx = static_cast<long double>(forces.fx[k]) - bx;
    const long double fy = static_cast<long double>(forces.fy[k]) - by;
    const long double moment = s.x[k] * fy - s.y[k] * fx + forces.torque[k];
    t.fx += fx, t.fy += fy, t.torque += moment;
    t.scale += std::fabs(static_cast<double>(s.x[k] * fy)) +
               std::fabs(static_cast<double>(s.y[k] * fx)) + std::fabs(forces.torque[k]);
  }
  return t;
}

// Every field's bits (the struct has padding, which memcmp would compare too).
bool same_bits(const WallReactions& a, const WallReactions& b) {
  const auto eq = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  return eq(a.wheel_torque_Nm, b.wheel_torque_Nm) && eq(a.ring_torque_Nm, b.ring_torque_Nm) &&
         eq(a.bottom_torque_Nm, b.bottom_torque_Nm) && eq(a.wheel_fx_N, b.wheel_fx_N) &&
         eq(a.wheel_fy_N, b.wheel_fy_N) && eq(a.ring_fx_N, b.ring_fx_N) &&
         eq(a.ring_fy_N, b.ring_fy_N) && eq(a.wheel_pressure_N_m, b.wheel_pressure_N_m) &&
         eq(a.ring_pressure_N_m, b.ring_pressure_N_m) && a.grain_contacts == b.grain_contacts &&
         a.wheel_contacts == b.wheel_contacts && a.ring_contacts == b.ring_contacts;
}

}  // namespace

TEST_CASE("the walls receive minus what they give, by the engine's own forces, every step",
          "[mechanics]") {
  test::CompressedCell cell = test::compressed_small_cell({"shear.omega=2"});
  Simulation& sim = cell.sc.sim;
  WallProbe probe;
  for (int step = 0; step < 40; ++step) {
    sim.advance(7);
    const DiskState forces = engine_forces_of(sim);
    const WallReactions w = probe.measure(sim);
    REQUIRE(w.wheel_contacts > 0);
    REQUIRE(w.ring_contacts > 0);
    REQUIRE(w.grain_contacts > 100);
    // Contact forces on the grains: the grains' mutual ones cancel (Newton's third law), so
    // what is left is exactly what the walls give, with the opposite force on the walls.
    const Totals t = free_totals(sim, forces, true);
    const double wall_scale = std::fabs(w.wheel_fx_N) + std::fabs(w.ring_fx_N) + 1e-3;
    CHECK(std::fabs(static_cast<double>(t.fx) - (w.wheel_fx_N + w.ring_fx_N)) < 1e-12 * wall_scale);
    CHECK(std::fabs(static_cast<double>(t.fy) - (w.wheel_fy_N + w.ring_fy_N)) < 1e-12 * wall_scale);
    // Torques about the axis: the grains' total is the walls' plus the bottom's.
    const Totals with_bottom = free_totals(sim, forces, false);
    const double walls_and_bottom = w.wheel_torque_Nm + w.ring_torque_Nm + w.bottom_torque_Nm;
    CHECK(std::fabs(static_cast<double>(with_bottom.torque) - walls_and_bottom) <
          1e-13 * static_cast<double>(with_bottom.scale));
  }
}

// Velocity Verlet's discrete balance: with v_h = v_n + dt/2 F_n/m, x_{n+1} = x_n + dt v_h and
// v_{n+1} = v_h + dt/2 F_{n+1}/m (and the spins likewise),
//   L_{n+1} − L_n = dt/2 (T_n + T_{n+1}),  T = Σ_free (x × F + τ),
// exactly in real arithmetic (x_{n+1} × v_h = x_n × v_h, since x_{n+1} − x_n ∥ v_h).
TEST_CASE("the free disks' angular momentum changes by dt times the trapezoid of the torques",
          "[mechanics]") {
  test::CompressedCell cell = test::compressed_small_cell({"shear.omega=2"});
  Simulation& sim = cell.sc.sim;
  sim.advance(500);
  const double dt = sim.model().dt_s;
  double worst = 0.0;
  for (int step = 0; step < 200; ++step) {
    const DiskView before = DiskView::of(sim.state().disks, sim.properties());
    const long double l0 = angular_momentum(before);
    const long double t0 = free_totals(sim, sim.state().disks, false).torque;
    sim.step();
    const DiskView after = DiskView::of(sim.state().disks, sim.properties());
    const long double l1 = angular_momentum(after);
    const long double t1 = free_totals(sim, sim.state().disks, false).torque;
    const long double predicted = 0.5L * dt * (t0 + t1);
    REQUIRE(std::fabs(static_cast<double>(predicted)) > 0.0);
    worst = std::max(worst, static_cast<double>(std::fabs((l1 - l0 - predicted) / predicted)));
  }
  INFO("worst relative error of the balance over 200 steps: " << worst);
  CHECK(worst < 1e-10);
}

TEST_CASE("every recorded wall value has the same bits on 1 and 2 threads", "[mechanics]") {
  const auto run = [](int threads) {
    test::ThreadsScope scope(threads);
    test::CompressedCell cell = test::compressed_small_cell({"shear.omega=2"});
    std::vector<WallReactions> out;
    WallProbe probe;
    for (int k = 0; k < 10; ++k) {
      cell.sc.sim.advance(50);
      out.push_back(probe.measure(cell.sc.sim));
    }
    return out;
  };
  const std::vector<WallReactions> one = run(1), two = run(2);
  REQUIRE(one.size() == two.size());
  for (std::size_t k = 0; k < one.size(); ++k)
    CHECK(same_bits(one[k], two[k]));
  // ... and the probe's answer does not depend on the candidate pairs it was given.
  test::CompressedCell cell = test::compressed_small_cell({"shear.omega=2"});
  cell.sc.sim.advance(500);
  const Simulation& sim = cell.sc.sim;
  const DiskView view = DiskView::of(sim.state().disks, sim.properties());
  const WallReactions from_list = WallProbe().measure(sim);
  const WallReactions from_grid =
      wall_reactions(find_contacts(sim.model().contact, view), view, sim.model().bottom,
                     sim.wall_geometry().wheel_radius_m, sim.state().walls.ring_radius_m);
  INFO("contacts from the list " << from_list.grain_contacts << " + " << from_list.wheel_contacts
       << " + " << from_list.ring_contacts << ", from the grid " << from_grid.grain_contacts
       << " + " << from_grid.wheel_contacts << " + " << from_grid.ring_contacts);
  INFO("wheel torque " << from_list.wheel_torque_Nm << " vs " << from_grid.wheel_torque_Nm);
  CHECK(same_bits(from_list, from_grid));
  // The torque-limited wheel's per-step reading is the frames' value, to the bit.
  WallProbe probe;
  const double on_wheel = probe.grains_on_wheel(sim);
  CHECK(on_wheel != 0.0);
  CHECK(on_wheel == -from_list.wheel_torque_Nm);
}

TEST_CASE("a torque-limited wheel whose limit is never reached keeps the rate drive's bits",
          "[mechanics]") {
  const auto hash_after = [](const std::vector<std::string>& drive) {
    std::vector<std::string> o{"shear.omega=2"};
    o.insert(o.end(), drive.begin(), drive.end());
    test::CompressedCell cell = test::compressed_small_cell(o);
    run_plan(cell.sc.sim, cell.sc.plan, cell.compressed_step + 3000);
    return state_hash(cell.sc.sim.state(), cell.sc.sim.properties());
  };
  const std::uint64_t rate = hash_after({});
  CHECK(hash_after({"shear.drive=\"torque_limited\"", "shear.max_torque=10",
                    "shear.wheel_inertia=1e-3"}) == rate);
  // A limit that is reached changes them (so the comparison can fail).
  CHECK(hash_after({"shear.drive=\"torque_limited\"", "shear.max_torque=1e-7",
                    "shear.wheel_inertia=1e-3"}) != rate);
}

TEST_CASE("a torque-limited wheel's steps in one advance keep the bits of one advance a step",
          "[mechanics]") {
  // A motor the grains overcome, so that its rate changes from step to step; the wheel's rate
  // read and set after every step, once inside one advance (its after_each), once by the
  // loop of single steps the drive ran before.
  const WheelDrive drive{DriveKind::torque_limited, 2e-5, 1e-5};
  const double target = 2.0;
  const auto run = [&](bool one_advance, int threads) {
    test::CompressedCell cell = test::compressed_small_cell(
        {"shear.omega=2", "shear.drive=\"torque_limited\"", "shear.max_torque=2e-5",
         "shear.wheel_inertia=1e-5"});
    Simulation& sim = cell.sc.sim;
    omp_set_num_threads(threads);
    WallProbe probe;
    int changed = 0;
    const Simulation::AfterStep motor = [&](Simulation& s) {
      changed += motor_step(s, drive, target, probe);
    };
    if (one_advance) {
      sim.advance(1500, motor);
    } else {
      for (int k = 0; k < 1500; ++k) {
        sim.advance(1);
        motor(sim);
      }
    }
    omp_set_num_threads(1);
    return std::pair{state_hash(sim.state(), sim.properties()), changed};
  };
  const auto [steps, changed] = run(false, 1);
  INFO("the wheel's rate changed after " << changed << " of 1500 steps");
  CHECK(changed > 100);
  CHECK(run(true, 1).first == steps);
  CHECK(run(true, 2).first == steps);
  CHECK(run(false, 2).first == steps);
}

TEST_CASE("the motor's step: exact at the target, T/I beyond the limit", "[mechanics]") {
  WheelDrive d{DriveKind::torque_limited, 2e-3, 4e-4};
  const double dt = 1e-5;
  // Below the limit the wheel stays at the target to the bit, whatever the grains' torque.
  for (const double grains : {0.0, -1.5e-3, 1.5e-3, -0.0})
    CHECK(driven_omega(d, 0.3, 0.3, grains, dt) == 0.3);
  // Beyond it: the limit and the grains' torque alone.
  CHECK(driven_omega(d, 0.0, 1e6, 0.0, dt) == 0.0 + dt * (0.0 + 2e-3) / 4e-4);
  CHECK(driven_omega(d, 0.3, 0.3, -5e-3, dt) == 0.3 + dt * (-5e-3 + 2e-3) / 4e-4);
}

TEST_CASE("a wheel no grain touches accelerates at max_torque / I exactly", "[mechanics]") {
  // One disk in the small cell's annulus, the motor aiming far above what it can reach.
  const Config c =
      load_config(test::source_path("tests/data/small_cell.toml"),
                  {"disks.n_small=1", "disks.n_large=0", "shear.omega=1e6",
                   "shear.drive=\"torque_limited\"", "shear.max_torque=3e-3",
                   "shear.wheel_inertia=2e-4"});
  Scenario sc = build_scenario(c);
  enter_phase(sc.sim, 0, sc.plan[0]);
  const std::uint64_t shear_start = sc.plan[sc.plan.size() - 2].end_step;
  run_plan(sc.sim, sc.plan, shear_start);
  REQUIRE(sc.sim.state().walls.wheel_omega_rad_s == c.protocol.shear_omega_rad_s);
  sc.sim.set_wheel_omega(0.0);  // the wheel at rest, the motor at its limit from here on
  double omega = 0.0;
  const double dt = sc.sim.model().dt_s;
  WallProbe probe;
  for (int k = 0; k < 2000; ++k) {
    run_plan(sc.sim, sc.plan, sc.sim.state().step + 1);
    REQUIRE(probe.measure(sc.sim).wheel_contacts == 0);
    omega = omega + dt * (0.0 + 3e-3) / 2e-4;
    REQUIRE(sc.sim.state().walls.wheel_omega_rad_s == omega);
  }
  CHECK(omega > 0.0);
}

TEST_CASE("a packing that resists more than the motor's limit stalls the wheel", "[mechanics]") {
  // The small compressed cell needs about 1e-4 N m at 2 rad/s; a motor of 1e-6 N m cannot.
  test::CompressedCell cell = test::compressed_small_cell(
      {"shear.omega=2", "shear.drive=\"torque_limited\"", "shear.max_torque=1e-6",
       "shear.wheel_inertia=1e-6"});
  Simulation& sim = cell.sc.sim;
  const double target = 2.0;
  double sum = 0.0;
  const int samples = 100;
  for (int k = 0; k < samples; ++k) {
    run_plan(sim, cell.sc.plan, sim.state().step + 100);
    sum += sim.state().walls.wheel_omega_rad_s;
  }
  const double mean = sum / samples;
  INFO("mean wheel rate " << mean << " rad/s of the target " << target);
  CHECK(std::fabs(mean) < 0.05 * target);
  CHECK(WallProbe().measure(sim).wheel_contacts > 0);  // held by grains, not run free
}

TEST_CASE("a torque-limited run: the same bits twice, on 1 and 2 threads, and stopped and resumed",
          "[mechanics]") {
  // A motor the grains overcome (its wheel's rate is state that changes every step).
  test::TempDir dir;
  const std::vector<std::string> motor = {
      "--set", "shear.omega=2", "--set", "shear.drive=\"torque_limited\"", "--set",
      "shear.max_torque=2e-5", "--set", "shear.wheel_inertia=1e-5"};
  const auto run = [&](const std::string& out, const std::string& until, const char* threads) {
    std::vector<std::string> a = {"run", test::source_path("tests/data/small_cell.toml"), "--out",
                                  out, "--until", until, "--threads", threads};
    a.insert(a.end(), motor.begin(), motor.end());
    return test::run_cli(a);
  };
  const auto whole = run(dir / "whole", "1.8", "1");
  REQUIRE(whole.status == 0);
  const std::string hash = test::output_value(whole.out, "state_hash");
  REQUIRE(!hash.empty());
  CHECK(test::output_value(run(dir / "again", "1.8", "1").out, "state_hash") == hash);
  CHECK(test::output_value(run(dir / "two", "1.8", "2").out, "state_hash") == hash);
  REQUIRE(run(dir / "stopped", "1.4", "2").status == 0);
  const auto resumed = test::run_cli({"resume", dir / "stopped", "--until", "1.8", "--threads", "1"});
  INFO(resumed.err);
  REQUIRE(resumed.status == 0);
  CHECK(test::output_value(resumed.out, "state_hash") == hash);
  // The motor was loaded: the wheel did not turn at its target all along.
  const std::vector<Frame> frames = read_frames(dir / "whole/frames");
  double slowest = 2.0;
  for (const Frame& f : frames)
    if (!f.mechanics.empty()) slowest = std::min(slowest, f.mechanics[kWheelOmega]);
  CHECK(slowest < 1.9);
}

TEST_CASE("a real run: T(r) flat across the gap without bottom friction, and frames' walls",
          "[mechanics]") {
  test::TempDir dir;
  const std::string run = dir / "run";
  REQUIRE(test::run_cli({"run", test::source_path("tests/data/small_cell.toml"), "--out", run,
                         "--set", "bottom.mu=0", "--set", "shear.omega=2", "--set",
                         "output.frame_every=0.02", "--until", "4"})
              .status == 0);
  const auto r = test::run_cli({"analyze", run, "--window", "2:4", "--no-plots"});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  const auto value = [&](const char* key) { return std::stod(test::output_value(r.out, key)); };
  const double wheel = value("wheel_torque_Nm"), err = value("wheel_torque_Nm_err");
  CHECK(wheel > 5 * err);                        // the wheel drives
  CHECK(value("ring_torque_Nm") < 0.0);          // the ring holds
  CHECK(value("bottom_torque_Nm") == 0.0);       // off
  CHECK(value("torque_balance_residual") < 3.0);  // T(r) = the wheel's torque in every circle
  CHECK(value("wheel_pressure_N_m") > 0.0);
  CHECK(value("ring_pressure_N_m") > 0.0);
  CHECK(value("z_mean") > 0.0);
  CHECK(value("wheel_omega_mean_rad_s") == 2.0);
  CHECK(value("wheel_stalled_fraction") == 0.0);
  // analysis.h5 holds the numbers of stress.csv (which prints 6 significant digits).
  {
    const Hdf5File h = Hdf5File::open_read(run + "/analysis/analysis.h5");
    std::istringstream csv(test::read_text(run + "/analysis/stress.csv"));
    std::vector<std::vector<double>> rows;
    for (std::string line; std::getline(csv, line);) {
      if (line.empty() || line[0] == '#' || line[0] == 'x') continue;
      std::vector<double> row;
      std::istringstream cells(line);
      for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
      rows.push_back(row);
    }
    REQUIRE(rows.size() > 5);
    const std::vector<double> rr = h.read_doubles("/stress/sigma_rr", rows.size());
    const std::vector<double> torque = h.read_doubles("/stress/torque_Nm", rows.size());
    for (std::size_t k = 0; k < rows.size(); ++k) {
      CHECK(rows[k][1] == Approx(rr[k]).epsilon(1e-5));
      if (k + 1 < rows.size()) CHECK(rows[k][13] == Approx(torque[k]).epsilon(1e-5));
    }
    CHECK(h.attr_string("/", "wheel_torque_Nm") == test::output_value(r.out, "wheel_torque_Nm"));
  }
  // What each frame recorded is a function of the frame alone: recomputed from it by the
  // engine's law, to the bit.
  const Config c = load_config(run + "/config.toml");
  const Scenario sc = build_scenario(c);
  const std::vector<Frame> frames = read_frames(run + "/frames");
  REQUIRE(frames.size() > 150);
  for (std::size_t k = 0; k < frames.size(); k += 17) {
    const Frame& f = frames[k];
    REQUIRE(f.mechanics.size() == kMechanicsCount);
    const DiskView view =
        DiskView::of_frame(f.position.data(), f.velocity.data(), f.spin.data(), sc.sim.properties());
    WallState walls;
    walls.wheel_omega_rad_s = f.mechanics[kWheelOmega];
    // The ring's radius: R_o once compressed, else moving (then not compared).
    if (f.time_s < c.protocol.compress_duration_s + 1e-9) continue;
    const std::vector<double> again = mechanics_row(
        wall_reactions(find_contacts(c.model.contact, view), view, c.model.bottom,
                       c.couette.wheel_radius_m, c.couette.ring_radius_m),
        walls);
    CHECK(std::memcmp(again.data(), f.mechanics.data(), sizeof(double) * kMechanicsCount) == 0);
  }
}

}  // namespace shearcell
