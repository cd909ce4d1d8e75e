// The watchdog stops an unstable run with exit status 3 and keeps the last good checkpoint.
#include <catch2/catch.hpp>
#include <filesystem>

#include "checkpoint.hpp"
#include "event_log.hpp"
#include "test_support.hpp"

using namespace shearcell;
namespace fs = std::filesystem;

TEST_CASE(
    "a wheel spun far too fast trips the watchdog: exit 3, event logged, last checkpoint kept",
    "[watchdog]") {
  test::TempDir dir;
  const std::string cell = test::source_path("tests/data/small_cell.toml");
  // 300 rad/s: the wheel's surface moves at 30 m/s and flings disks beyond any speed the
  // paper's cell can produce.
  const auto r = test::run_cli({"run", cell, "--out", dir / "run", "--set", "shear.omega=300"});
  CHECK(r.status == 3);
  CHECK(r.err.find("instability") != std::string::npos);
  const auto events = check_event_log(test::read_text(dir / "run/events.jsonl")).events;
  REQUIRE_FALSE(events.empty());
  CHECK(events.back().type == "instability_detected");
  CHECK(events.back().payload.find("\"disk\":") != std::string::npos);
  CHECK(events.back().payload.find("\"cause\":") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "run/final_state.csv"));
  // The newest checkpoint is the last good state, before the instability.
  std::string newest;
  for (const auto& e : fs::directory_iterator(dir / "run/checkpoints"))
    newest = std::max(newest, e.path().string());
  const Checkpoint c = read_checkpoint(newest);
  CHECK(c.state.step < events.back().step);
}

TEST_CASE("the watchdog stays quiet on the paper's scene through compression and shear",
          "[watchdog]") {
  test::TempDir dir;
  const auto r = test::run_cli({"run", test::source_path("configs/paper/nu0828.toml"), "--out",
                                dir / "run", "--until", "2.5", "--set", "output.frame_every=0",
                                "--set", "watchdog.every=20"});
  CHECK(r.status == 0);
  CHECK(r.err.find("instability") == std::string::npos);
}

TEST_CASE(
    "each watchdog cause fires on a scene made to provoke it, and resume from the kept "
    "checkpoint meets it again at the same step",
    "[watchdog]") {
  test::TempDir dir;
  // Two disks meeting head-on at 4 m/s: their overlap passes 0.1 d (k_n = 352.1 N/m).
  test::write_text(dir / "head.csv",
                   "id,x,y,vx,vy,spin,diameter,mass,fixed\n"
                   "0,-0.01,0,2,0,0,0.00742,0.000275,0\n1,0.01,0,-2,0,0,0.00742,0.000275,0\n");
  // Two disks at the same place: the line of centres is undefined, the force NaN.
  test::write_text(dir / "same.csv",
                   "id,x,y,vx,vy,spin,diameter,mass,fixed\n"
                   "0,0,0,0,0,0,0.00742,0.000275,0\n1,0,0,0,0,0,0.00742,0.000275,0\n");
  const auto particles = [&](const std::string& csv, const std::string& extra) {
    const std::string path = dir / (csv + ".toml");
    test::write_text(path, "scene = \"particles\"\n[particles]\nfile = \"" + (dir / csv) +
                               "\"\nuntil = 0.05\n[output]\ncheckpoint_every = 0.001\n" + extra);
    return path;
  };
  struct Case {
    std::string name;
    std::vector<std::string> args;
  };
  const std::string cell = test::source_path("tests/data/small_cell.toml");
  const std::vector<Case> cases = {
      {"overlap", {"run", particles("head.csv", ""), "--out", dir / "overlap"}},
      {"nan",
       {"run", particles("same.csv", "[watchdog]\nmax_overlap = 0\n"), "--out", dir / "nan"}},
      // The wheel at 300 rad/s with the speed and overlap limits off: disks break through
      // the ring's teeth.
      {"escaped",
       {"run", cell, "--out", dir / "escaped", "--set", "shear.omega=300", "--set",
        "watchdog.max_speed=0", "--set", "watchdog.max_overlap=0"}},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const auto r = test::run_cli(c.args);
    CHECK(r.status == 3);
    CHECK(r.err.find("instability: " + c.name + " at step") != std::string::npos);
    const std::string run = c.args[3];
    const auto events = check_event_log(test::read_text(run + "/events.jsonl")).events;
    REQUIRE_FALSE(events.empty());
    CHECK(events.back().type == "instability_detected");
    CHECK(events.back().payload.find("\"cause\":\"" + c.name + "\"") != std::string::npos);
    const auto again = test::run_cli({"resume", run});
    if (c.name == "nan") {
      // NaN from the first step on: there never was a good state, so nothing to resume.
      CHECK(again.status == 2);
      CHECK(again.err.find("no valid checkpoint to resume from") != std::string::npos);
      continue;
    }
    // Resume goes on from the last good checkpoint and, the run being deterministic, meets
    // the same instability at the same step.
    CHECK(again.status == 3);
    const auto after = check_event_log(test::read_text(run + "/events.jsonl")).events;
    REQUIRE_FALSE(after.empty());
    CHECK(after.back().type == "instability_detected");
    CHECK(after.back().step == events.back().step);
    CHECK(after.back().state_hash == events.back().state_hash);
  }
}
