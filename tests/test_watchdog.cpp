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
