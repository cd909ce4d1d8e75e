// Same config, same bits: twice over, and with 1 or 2 threads (SPEC.md §3.1).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "checkpoint.hpp"
#include "config.hpp"
#include "frames.hpp"
#include "test_support.hpp"

using namespace shearcell;

namespace {

// The state_hash of every event, in order: what a run's log says it went through.
std::vector<std::string> event_hashes(const std::string& events_path) {
  std::vector<std::string> out;
  std::istringstream in(test::read_text(events_path));
  std::string line;
  while (std::getline(in, line)) {
    const auto at = line.find("\"state_hash\":\"");
    out.push_back(at == std::string::npos ? "" : line.substr(at + 14, 16));
  }
  return out;
}

}  // namespace

TEST_CASE("the same config run twice, on 1 or 2 threads, gives the same bits", "[determinism]") {
  test::TempDir dir;
  const std::string cfg = test::source_path("configs/quickstart.toml");
  const auto a =
      test::run_cli({"run", cfg, "--out", dir / "a", "--until", "2.3", "--threads", "1"});
  const auto b =
      test::run_cli({"run", cfg, "--out", dir / "b", "--until", "2.3", "--threads", "1"});
  const auto c =
      test::run_cli({"run", cfg, "--out", dir / "c", "--until", "2.3", "--threads", "2"});
  REQUIRE(a.status == 0);
  REQUIRE(b.status == 0);
  REQUIRE(c.status == 0);
  const std::string hash = test::output_value(a.out, "state_hash");
  REQUIRE(hash.size() == 16);
  CHECK(test::output_value(b.out, "state_hash") == hash);
  CHECK(test::output_value(c.out, "state_hash") == hash);
  // The files agree too: the final state byte for byte, the log hash for hash.
  const std::string final_a = test::read_text(dir / "a/final_state.csv");
  CHECK(final_a.size() > 100000);
  CHECK(test::read_text(dir / "b/final_state.csv") == final_a);
  CHECK(test::read_text(dir / "c/final_state.csv") == final_a);
  CHECK(test::read_text(dir / "c/config.toml") == test::read_text(dir / "a/config.toml"));
  const auto hashes = event_hashes(dir / "a/events.jsonl");
  CHECK(hashes.size() >= 7);  // run_started, 3 phases started and finished, run_finished
  CHECK(event_hashes(dir / "b/events.jsonl") == hashes);
  CHECK(event_hashes(dir / "c/events.jsonl") == hashes);
  CHECK(hashes.back() == hash);
}

TEST_CASE("a different seed gives a different run", "[determinism]") {
  test::TempDir dir;
  const std::string cfg = test::source_path("configs/quickstart.toml");
  const auto a = test::run_cli({"run", cfg, "--out", dir / "a", "--until", "0.05"});
  const auto b =
      test::run_cli({"run", cfg, "--out", dir / "b", "--until", "0.05", "--set", "seed=2"});
  REQUIRE(a.status == 0);
  REQUIRE(b.status == 0);
  CHECK(test::output_value(a.out, "state_hash") != test::output_value(b.out, "state_hash"));
}

TEST_CASE(
    "verlet_half, the attraction clamp and a particles scene give the same bits on 1 and "
    "2 threads",
    "[determinism]") {
  test::TempDir dir;
  const std::string cell = test::source_path("tests/data/small_cell.toml");
  const auto hash_of = [&](const std::vector<std::string>& args) {
    const auto r = test::run_cli(args);
    INFO(r.err);
    REQUIRE(r.status == 0);
    return test::output_value(r.out, "state_hash");
  };
  std::vector<std::string> hashes;
  for (const char* set : {"time.integrator=\"verlet_half\"", "contact.clamp_attraction=true"}) {
    std::string h[2];
    for (int t = 0; t < 2; ++t)
      h[t] =
          hash_of({"run", cell, "--out", dir / (std::string(set).substr(0, 6) + std::to_string(t)),
                   "--until", "1.1", "--threads", t == 0 ? "1" : "2", "--set", set});
    INFO(set);
    CHECK(h[0] == h[1]);
    hashes.push_back(h[0]);
  }
  CHECK(hashes[0] != hashes[1]);
  // A particles scene seeded by a Couette run's final_state.csv (wall disks fixed).
  const std::string seed_csv = dir / "time.i0/final_state.csv";
  test::write_text(dir / "particles.toml", "scene = \"particles\"\n[particles]\nfile = \"" +
                                               seed_csv + "\"\nuntil = 0.05\n");
  const std::string p1 =
      hash_of({"run", dir / "particles.toml", "--out", dir / "p1", "--threads", "1"});
  const std::string p2 =
      hash_of({"run", dir / "particles.toml", "--out", dir / "p2", "--threads", "2"});
  CHECK(p1 == p2);
  CHECK(test::read_text(dir / "p1/final_state.csv") == test::read_text(dir / "p2/final_state.csv"));
  // final_state.csv is written at round-trip precision: the particles scene starts from the
  // Couette run's last state to the bit (positions, velocities, spins).
  const auto newest = [](const std::string& d, bool oldest) {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(d)) names.push_back(e.path());
    std::sort(names.begin(), names.end());
    return oldest ? names.front() : names.back();
  };
  const Checkpoint end = read_checkpoint(newest(dir / "time.i0/checkpoints", false));
  const std::vector<Frame> frames = read_frames(dir / "p1/frames");
  REQUIRE_FALSE(frames.empty());
  const Frame& first = frames.front();  // the particles run's initial state
  REQUIRE(first.step == 0);
  REQUIRE(first.spin.size() == end.props.size());
  const DiskState& a = end.state.disks;
  std::size_t differ = 0, free_disks = 0;
  for (std::size_t k = 0; k < end.props.size(); ++k) {
    if (a.x[k] != first.position[2 * k] || a.y[k] != first.position[2 * k + 1]) ++differ;
    if (!is_mobile(end.props.kind[k])) continue;  // a wall disk keeps its place, not its motion
    ++free_disks;
    if (a.vx[k] != first.velocity[2 * k] || a.vy[k] != first.velocity[2 * k + 1] ||
        a.spin[k] != first.spin[k])
      ++differ;
  }
  CHECK(free_disks == 580);
  CHECK(differ == 0);
}

TEST_CASE("keys and every --help print what they promise", "[determinism]") {
  const auto keys = test::run_cli({"keys"});
  CHECK(keys.status == 0);
  for (const char* key : {"shear.omega", "contact.k_n", "output.frame_every", "watchdog.every"})
    CHECK(keys.out.find(key) != std::string::npos);
  for (const char* cmd : {"check", "run", "resume", "branch", "replay", "diff", "log", "analyze",
                          "export", "sweep", "bench", "accuracy", "stress", "keys"}) {
    const auto help = test::run_cli({cmd, "--help"});
    INFO(cmd << ": " << help.out);
    CHECK(help.status == 0);
    CHECK(help.out.find("Usage:") != std::string::npos);
  }
  const auto top = test::run_cli({"--help"});
  for (const char* cmd : {"check", "run", "resume", "branch", "replay", "diff", "log", "analyze",
                          "export", "sweep", "bench", "accuracy", "stress", "keys"})
    CHECK(top.out.find(cmd) != std::string::npos);
}

namespace {

// What a command prints on stdout (its stdio tables), run as a process of its own.
test::CliResult run_process(const std::string& args) {
  const std::string cmd = std::string(SHEARCELL_BINARY) + " " + args + " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  test::CliResult r{-1, "", ""};
  if (!p) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) r.out += buf;
  r.status = pclose(p);
  return r;
}

// The whitespace-separated fields of the first line of `out` that starts with `start`.
std::vector<std::string> row_of(const std::string& out, const std::string& start) {
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(start, 0) == 0) {
      std::istringstream fields(line);
      std::vector<std::string> f;
      for (std::string x; fields >> x;) f.push_back(x);
      return f;
    }
  return {};
}

// The state_hash column of bench's rows for 1 and 2 threads, in order.
std::vector<std::string> bench_hashes(const std::string& out) {
  std::istringstream in(out);
  std::vector<std::string> hashes;
  for (std::string line; std::getline(in, line);) {
    std::istringstream row(line);
    std::string threads;
    row >> threads;
    if (threads != "1" && threads != "2") continue;
    std::string last;
    for (std::string w; row >> w;) last = w;
    hashes.push_back(last);
  }
  return hashes;
}

}  // namespace

TEST_CASE("bench prints its columns, and 1 and 2 threads end in the same state", "[determinism]") {
  // bench prints through stdio, so it runs as its own process here.
  const test::CliResult r =
      run_process("bench '" + test::source_path("tests/data/small_cell.toml") +
                  "' --threads 1,2 --steps 300 --warmup 0.05 --stages 3");
  INFO(r.out);
  REQUIRE(r.status == 0);
  for (const char* col : {"us/step", "particle-steps/s", "s/rotation", "state_hash"})
    CHECK(r.out.find(col) != std::string::npos);
  // --stages: each stage of the step timed alone, a figure per stage.
  const std::size_t st = r.out.find("stages, 1 thread, fastest of 3 runs each (us): pair pass ");
  REQUIRE(st != std::string::npos);
  CHECK(std::stod(r.out.substr(st + 57)) > 0.0);
  for (const char* stage : {"gather+kick ", "kick+drift ", "walls ", "sum "})
    CHECK(r.out.find(stage, st) != std::string::npos);
  const std::vector<std::string> hashes = bench_hashes(r.out);
  REQUIRE(hashes.size() == 2);
  CHECK(hashes[0].size() == 16);
  CHECK(hashes[0] == hashes[1]);
}

namespace {

// bench on the small cell with `options` naming variants: exit 0, a header line for each
// (in the order of `headers`), one row each, all ending in the same state hash; and with
// `bad` instead, exit status 2 and a message containing `complaint`.
void check_bench_variants(const std::string& options, const std::vector<std::string>& headers,
                          const std::vector<std::string>& bad, const std::string& complaint,
                          const std::string& warmup = "0.05") {
  const test::CliResult r =
      run_process("bench '" + test::source_path("tests/data/small_cell.toml") +
                  "' --steps 300 --warmup " + warmup + " " + options);
  INFO(r.out);
  REQUIRE(r.status == 0);
  std::size_t after = 0;
  for (const std::string& header : headers) {
    const std::size_t at = r.out.find(header);
    REQUIRE(at != std::string::npos);
    CHECK(at >= after);
    after = at;
  }
  const std::vector<std::string> hashes = bench_hashes(r.out);
  REQUIRE(hashes.size() == headers.size());
  CHECK(hashes[0].size() == 16);
  for (const std::string& h : hashes) CHECK(h == hashes[0]);
  std::vector<std::string> args = {"bench", test::source_path("tests/data/small_cell.toml"),
                                   "--steps", "10"};
  args.insert(args.end(), bad.begin(), bad.end());
  const auto refused = test::run_cli(args);
  CHECK(refused.status == 2);
  CHECK(refused.err.find(complaint) != std::string::npos);
}

}  // namespace

TEST_CASE("bench times each kernel set it is asked for, and all end in the same state",
          "[determinism]") {
  // Scalar and AVX2 run on every machine CI runs on (AVX-512 where there is one: the
  // [forces] test holds it to the others).
  check_bench_variants("--threads 1 --kernels scalar,avx2", {"# scalar kernels", "# avx2 kernels"},
                       {"--kernels", "sse"}, "'sse' is not a kernel set");
}

TEST_CASE("bench times the one pass, swept or not, and the two passes, to the same state",
          "[determinism]") {
  // The small cell takes two passes by its size: asked for, it takes the others too; one
  // thread's sweep, allowed to, takes steps several at a time ("paired") once the ring stands
  // (from t = 1.1 s).
  check_bench_variants(
      "--threads 1 --passes one,swept,paired,two",
      {" kernels, one\n", " kernels, swept\n", " kernels, paired\n", " kernels, two\n"},
      {"--passes", "three"}, "'three' is not a step (one, swept, paired, two)", "1.2");
}

TEST_CASE("bench times a run directory from its newest checkpoint", "[determinism]") {
  test::TempDir dir;
  const std::string run = dir / "run";
  REQUIRE(test::run_cli({"run", test::source_path("tests/data/small_cell.toml"), "--out", run,
                         "--until", "0.3"})
              .status == 0);
  const test::CliResult r = run_process("bench '" + run + "' --threads 1,2 --steps 200 --warmup 0");
  INFO(r.out);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("timed from t = 0.3 s") != std::string::npos);
  const std::vector<std::string> hashes = bench_hashes(r.out);
  REQUIRE(hashes.size() == 2);
  CHECK(hashes[0] == hashes[1]);
  // A directory that is not a run: one message, exit status 2.
  const auto bad = test::run_cli({"bench", std::string(dir / "nothing_here"), "--steps", "10"});
  std::filesystem::create_directories(dir / "empty");
  const auto empty = test::run_cli({"bench", std::string(dir / "empty"), "--steps", "10"});
  CHECK(empty.status == 2);
  CHECK(empty.err.find("not a run directory") != std::string::npos);
  CHECK(bad.status == 2);
}

TEST_CASE("bench takes the steps a run takes, a torque-limited wheel's motor included",
          "[determinism]") {
  // A motor the grains overcome: the wheel's rate changes, so a bench that stepped the rate
  // drive would end elsewhere.
  test::TempDir dir;
  const std::string cell = test::source_path("tests/data/small_cell.toml"), run = dir / "run";
  const std::vector<std::string> motor = {"shear.omega=2", "shear.drive=\"torque_limited\"",
                                          "shear.max_torque=2e-5", "shear.wheel_inertia=1e-5"};
  std::vector<std::string> args = {"run", cell, "--out", run, "--until", "1.2"};
  for (const std::string& m : motor) args.insert(args.end(), {"--set", m});
  REQUIRE(test::run_cli(args).status == 0);
  const test::CliResult b = run_process("bench '" + run + "' --threads 1,2 --steps 300 --warmup 0");
  INFO(b.out);
  REQUIRE(b.status == 0);
  const std::vector<std::string> hashes = bench_hashes(b.out);
  REQUIRE(hashes.size() == 2);
  CHECK(hashes[0] == hashes[1]);
  // The run resumed for the same 300 steps.
  const double dt = load_config(cell, motor).model.dt_s;
  char until[64];
  std::snprintf(until, sizeof until, "%.17g",
                static_cast<double>(std::llround(1.2 / dt) + 300) * dt);
  const test::CliResult r = test::run_cli({"resume", run, "--until", until});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("state_hash = " + hashes[0]) != std::string::npos);
}

TEST_CASE("accuracy --quick measures errors that shrink with dt; stress --quick finds the limit",
          "[determinism]") {
  test::TempDir dir;
  const auto acc = run_process("accuracy --quick --out '" + (dir / "acc") + "'");
  INFO(acc.out);
  REQUIRE(acc.status == 0);
  // integrator t_c/dt dt_s wall_s/sim_s err_e err_t_c err_energy err_x/d err_profile
  const auto coarse = row_of(acc.out, "verlet           20");
  const auto fine = row_of(acc.out, "verlet           50");
  REQUIRE(coarse.size() == 9);
  REQUIRE(fine.size() == 9);
  for (const int col : {4, 5, 6, 7}) {  // restitution, contact duration, energy, positions
    INFO("column " << col);
    CHECK(std::stod(fine[col]) < std::stod(coarse[col]));
  }
  CHECK(std::stod(fine[4]) < 0.005);  // restitution within 0.5 % of the exact value at t_c/50
  CHECK(acc.out.find("recommended dt = 4.35") != std::string::npos);
  const std::string csv = test::read_text(dir / "acc/accuracy.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 3);  // header and two rows

  const auto st = run_process("stress --quick --shear 0.1");
  INFO(st.out);
  REQUIRE(st.status == 0);
  // run (5 words) dt_s w0*dt outcome ...
  const auto stable = row_of(st.out, "small cell, dt = t_c/50");
  const auto broken = row_of(st.out, "small cell, dt = t_c/1.4");
  REQUIRE(stable.size() >= 8);
  REQUIRE(broken.size() >= 8);
  CHECK(std::stod(stable[6]) < 2.0);
  CHECK(stable[7] == "stable");
  CHECK(std::stod(broken[6]) > 2.0);  // past velocity Verlet's limit omega_0 dt < 2 ...
  CHECK(broken[7] != "stable");       // ... the watchdog stops it
}

TEST_CASE(
    "bench --tune prints each threshold, and a threshold from the environment changes "
    "the schedule, never the bits",
    "[determinism]") {
  const std::string cell = test::source_path("tests/data/small_cell.toml");
  const test::CliResult tune = run_process("bench '" + cell + "' --tune --tune-sizes 500,1500");
  INFO(tune.out);
  REQUIRE(tune.status == 0);
  for (const char* key : {"SHEARCELL_ONE_PASS_FROM=", "SHEARCELL_SWEEP_FROM_PER_THREAD=",
                          "SHEARCELL_SEVERAL_FROM="}) {
    const std::size_t at = tune.out.find(std::string("\n") + key);
    REQUIRE(at != std::string::npos);
    CHECK(std::stoull(tune.out.substr(at + 1 + std::strlen(key))) >= 500);
  }
  // The small cell (580 free disks) takes two passes by default; with the threshold of the
  // scalar kernels (narrower than AVX-512) from the environment, the one pass; the same
  // state either way.
  const std::string bench =
      "bench '" + cell + "' --threads 1 --steps 300 --warmup 0.05 --kernels scalar";
  const test::CliResult by_default = run_process(bench);
  setenv("SHEARCELL_ONE_PASS_FROM_NARROW", "1", 1);
  const test::CliResult tuned = run_process(bench);
  unsetenv("SHEARCELL_ONE_PASS_FROM_NARROW");
  INFO(by_default.out << tuned.out);
  REQUIRE(by_default.status == 0);
  REQUIRE(tuned.status == 0);
  CHECK(by_default.out.find("# scalar kernels, two\n") != std::string::npos);
  CHECK(tuned.out.find("# scalar kernels, one\n") != std::string::npos);
  const std::vector<std::string> a = bench_hashes(by_default.out), b = bench_hashes(tuned.out);
  REQUIRE(a.size() == 1);
  REQUIRE(b.size() == 1);
  CHECK(a[0] == b[0]);
  // Not a count: refused with exit status 2, naming the variable, and nothing written.
  test::TempDir dir;
  const std::string out = dir / "run";
  setenv("SHEARCELL_SEVERAL_FROM", "many", 1);
  const auto refused = test::run_cli({"run", cell, "--out", out, "--until", "0.01"});
  unsetenv("SHEARCELL_SEVERAL_FROM");
  CHECK(refused.status == 2);
  CHECK(refused.err.find("SHEARCELL_SEVERAL_FROM = 'many' is not a positive integer") !=
        std::string::npos);
  CHECK_FALSE(std::filesystem::exists(out));
}
