// Sweeps (issue 9): a sweep killed mid-way and run again ends as the uninterrupted sweep,
// --status reads each member's own log, a bad member fails alone, a bad sweep file is
// refused with status 2 and nothing written.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <map>
#include <thread>

#include "event_log.hpp"
#include "sweep_cmd.hpp"
#include "test_support.hpp"

using namespace shearcell;
namespace fs = std::filesystem;

namespace {

// A sweep file over the three small cells of tests/data/sweep/, sheared until `until`.
std::string sweep_file(const test::TempDir& dir, const std::string& name, const std::string& extra,
                       const std::string& configs = "") {
  const std::string cells = test::source_path("tests/data/sweep/cell_*.toml");
  test::write_text(dir / name, "[sweep]\nconfigs = [\"" + cells + "\"" + configs +
                                   "]\nset = [\"shear.until=2.5\"]\n" + extra);
  return dir / name;
}

// member -> (checkpoint step -> state hash), and the member's final state hash under "end".
std::map<std::string, std::map<std::string, std::string>> member_hashes(const std::string& dir) {
  std::map<std::string, std::map<std::string, std::string>> out;
  for (const char* m : {"cell_a", "cell_b", "cell_c"})
    for (const EventLine& e :
         check_event_log(test::read_text(dir + "/" + m + "/events.jsonl")).events) {
      if (e.type == "checkpoint_written") out[m][std::to_string(e.step)] = e.state_hash;
      if (e.type == "run_finished") out[m]["end"] = e.state_hash;
    }
  return out;
}

// Every checkpoint of the uninterrupted sweep is in the other with the same hash, and the
// final states are equal (a stopped run has extra checkpoints where it stopped).
void require_same_results(const std::string& whole, const std::string& other) {
  const auto a = member_hashes(whole), b = member_hashes(other);
  REQUIRE(a.size() == 3);
  for (const auto& [member, hashes] : a) {
    REQUIRE(b.count(member) == 1);
    REQUIRE(hashes.count("end") == 1);
    for (const auto& [step, hash] : hashes) {
      INFO(member << " at " << step);
      REQUIRE(b.at(member).count(step) == 1);
      CHECK(b.at(member).at(step) == hash);
    }
  }
}

}  // namespace

TEST_CASE("a sweep killed mid-way and run again ends with the hashes of an uninterrupted one",
          "[sweep]") {
  test::TempDir dir;
  const std::string file =
      sweep_file(dir, "three.toml", "[analysis]\nwindow = \"1.5:2.5\"\nevery = 0.5\n");
  const auto whole = test::run_cli({"sweep", file, "--out", dir / "whole", "--jobs", "2"});
  INFO(whole.err);
  REQUIRE(whole.status == 0);
  CHECK(whole.err.find("2 jobs x 1 thread(s)") != std::string::npos);

  // The same sweep as a process of its own, SIGKILLed once a member has a checkpoint past
  // compression (timed by the run's progress, not by a delay).
  const std::string killed = dir / "killed";
  const pid_t pid = test::spawn({"sweep", file, "--out", killed, "--jobs", "2"});
  const auto has_progress = [&] {
    for (const char* m : {"cell_a", "cell_b"})
      if (fs::exists(killed + "/" + m + "/checkpoints/ckpt_000000028715_p2.h5")) return true;
    return false;
  };
  for (int wait = 0; wait < 3000 && !has_progress(); ++wait)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  REQUIRE(has_progress());
  REQUIRE(kill(pid, SIGKILL) == 0);  // the sweep was alive: its kill took effect
  int status = 0;
  waitpid(pid, &status, 0);
  CHECK(WIFSIGNALED(status));
  // Its members got SIGTERM with it and stop at a checkpoint; wait until none is locked.
  const auto st = [&] { return test::run_cli({"sweep", killed, "--status"}).out; };
  for (int wait = 0; wait < 2000 && st().find("running") != std::string::npos; ++wait)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const std::string mid = st();
  INFO(mid);
  CHECK(mid.find("finished = 3") == std::string::npos);  // it was stopped before the end
  // Each member that was running says so in its own log: its last event `stopped`, at the
  // step of the checkpoint written just before (what SIGTERM does; a member killed outright
  // would end without either, and --status would call it interrupted).
  CHECK(mid.find("interrupted") == std::string::npos);
  int stopped = 0;
  for (const char* m : {"cell_a", "cell_b", "cell_c"}) {
    const std::string log_path = killed + "/" + m + "/events.jsonl";
    if (!fs::exists(log_path)) continue;
    const auto events = check_event_log(test::read_text(log_path)).events;
    if (events.empty() || events.back().type != "stopped") continue;
    ++stopped;
    REQUIRE(events.size() >= 2);
    CHECK(events[events.size() - 2].type == "checkpoint_written");
    CHECK(events[events.size() - 2].step == events.back().step);
  }
  CHECK(stopped >= 1);
  const auto rerun = test::run_cli({"sweep", file, "--out", killed, "--jobs", "2"});
  INFO(rerun.err);
  REQUIRE(rerun.status == 0);
  require_same_results(dir / "whole", killed);
  CHECK(test::run_cli({"sweep", killed, "--status"}).out.find("finished = 3") != std::string::npos);
  CHECK(test::read_text(killed + "/summary.csv").find("cell_b,0.699562") != std::string::npos);
  // Relaxation windows of 0.5 s from the end of compression (1 s) to 2.5 s: 3 per member.
  const std::string rel = test::read_text(killed + "/relaxation.csv");
  CHECK(std::count(rel.begin(), rel.end(), '\n') == 1 + 3 * 3);
  CHECK(rel.find("cell_c,2,2.5,") != std::string::npos);
  // A rerun of a finished sweep has nothing to do.
  CHECK(test::run_cli({"sweep", file, "--out", killed}).status == 0);
  require_same_results(dir / "whole", killed);
}

TEST_CASE(
    "a member with a bad config fails alone, an unstable one is recorded, failed ones "
    "run again with --retry-failed; bad sweep files are refused",
    "[sweep]") {
  test::TempDir dir;
  test::write_text(dir / "bad.toml", "scene = \"couette\"\n[disks]\nn_small = -3\n");
  // A watchdog that stops at the first overlap over 1e-9 d: exit 3, an instability.
  const std::string cell = test::read_text(test::source_path("tests/data/sweep/cell_a.toml"));
  test::write_text(dir / "shaky.toml", cell + "\n[watchdog]\nmax_overlap = 1e-9\n");
  const std::string file = sweep_file(
      dir, "mixed.toml", "", ", \"" + (dir / "bad.toml") + "\", \"" + (dir / "shaky.toml") + "\"");
  const auto r = test::run_cli({"sweep", file, "--out", dir / "mixed", "--jobs", "2"});
  CHECK(r.status == 1);
  const std::string status = test::run_cli({"sweep", dir / "mixed", "--status"}).out;
  INFO(status);
  CHECK(status.find("finished = 3") != std::string::npos);
  CHECK(status.find("failed = 1") != std::string::npos);
  CHECK(status.find("unstable = 1") != std::string::npos);
  CHECK(test::read_text(dir / "mixed/logs/bad.failed").find("n_small") != std::string::npos);
  // The watchdog's exit (3) records an instability, not a failure.
  CHECK_FALSE(fs::exists(dir / "mixed/logs/shaky.failed"));
  CHECK(r.err.find("shaky unstable (exit 3)") != std::string::npos);
  // Mended, the failed member runs again only when asked to.
  test::write_text(dir / "bad.toml", cell);
  CHECK(test::run_cli({"sweep", file, "--out", dir / "mixed", "--jobs", "2"}).status == 1);
  CHECK(test::run_cli({"sweep", dir / "mixed", "--status"}).out.find("failed = 1") !=
        std::string::npos);
  const auto retried =
      test::run_cli({"sweep", file, "--out", dir / "mixed", "--jobs", "2", "--retry-failed"});
  INFO(retried.err);
  const std::string after = test::run_cli({"sweep", dir / "mixed", "--status"}).out;
  INFO(after);
  CHECK(after.find("finished = 4") != std::string::npos);
  CHECK(after.find("failed") == std::string::npos);
  CHECK(after.find("unstable = 1") != std::string::npos);  // an instability is not a failure
  // ... and is never run again: resumed, it would meet the same instability, bit for bit.
  int resumed = 0, unstable = 0;
  for (const EventLine& e :
       check_event_log(test::read_text(dir / "mixed/shaky/events.jsonl")).events) {
    resumed += e.type == "resumed";
    unstable += e.type == "instability_detected";
  }
  CHECK(resumed == 0);
  CHECK(unstable == 1);

  struct Case {
    std::string text, message;
  };
  for (const Case& c : std::vector<Case>{
           {"[sweep]\nconfigs = []\n", "sweep.configs' must be a non-empty array"},
           {"[sweep]\nconfigz = [\"x.toml\"]\n", "unknown key 'sweep.configz'"},
           {"[sweep]\nconfigs = [\"nothing-*.toml\"]\n", "matches no config file"},
           {"[sweep]\nconfigs = [\"" + test::source_path("tests/data/sweep/cell_a.toml") +
                "\"]\n[branch]\nat = 5\nkey = \"shear.omega\"\nvalues = [0.1]\nuntil = 1\n",
            "branch.until' must be after branch.at"}}) {
    test::write_text(dir / "s.toml", c.text);
    const auto b = test::run_cli({"sweep", dir / "s.toml", "--out", dir / "never"});
    INFO(c.text);
    CHECK(b.status == 2);
    CHECK(b.err.find(c.message) != std::string::npos);
    CHECK(!fs::exists(dir / "never"));
  }
}

TEST_CASE("a Slurm sweep script asks for a warning signal and requeues itself", "[sweep]") {
  test::TempDir dir;
  const std::string file = sweep_file(dir, "three.toml", "");
  const auto r = test::run_cli({"sweep", file, "--out", dir / "s", "--slurm", "--dry-run", "--time",
                                "00:10:00", "--partition", "debug"});
  REQUIRE(r.status == 0);
  const std::string script = test::read_text(dir / "s/sweep.sbatch");
  CHECK(script.find("#SBATCH --array=0-2") != std::string::npos);
  CHECK(script.find("#SBATCH --signal=B:TERM@120") != std::string::npos);
  CHECK(script.find("#SBATCH --requeue") != std::string::npos);
  CHECK(script.find("#SBATCH --partition=debug") != std::string::npos);
  CHECK(script.find("scontrol requeue") != std::string::npos);
  CHECK(script.find("--member \"$SLURM_ARRAY_TASK_ID\"") != std::string::npos);
  CHECK(!fs::exists(dir / "s/sweep_branches.sbatch"));
  // A branch scan: its members in a second array, after the first.
  const std::string scan =
      sweep_file(dir, "scan.toml",
                 "[branch]\nat = 1.5\nkey = \"shear.omega\"\nvalues = [0.05, 0.2]\n"
                 "until = 2.0\n");
  REQUIRE(test::run_cli({"sweep", scan, "--out", dir / "scan", "--slurm", "--dry-run"}).status ==
          0);
  CHECK(test::read_text(dir / "scan/sweep.sbatch").find("#SBATCH --array=0-2") !=
        std::string::npos);
  CHECK(test::read_text(dir / "scan/sweep_branches.sbatch").find("#SBATCH --array=3-8") !=
        std::string::npos);
  CHECK(test::read_text(dir / "scan/members.tsv").find("cell_b-shear.omega-0.2\tbranch") !=
        std::string::npos);
  // A task runs one member, as the array would, and --check says when it is done.
  CHECK(test::run_cli({"sweep", dir / "s", "--member", "1", "--check"}).status == 1);
  CHECK(test::run_cli({"sweep", dir / "s", "--member", "1", "--threads-per-job", "1"}).status == 0);
  CHECK(test::run_cli({"sweep", dir / "s", "--member", "1", "--check"}).status == 0);
  CHECK(test::run_cli({"sweep", dir / "s", "--status"})
            .out.find("cell_b                       finished") != std::string::npos);
}

TEST_CASE("SIGINT or SIGTERM to a sweep stops every running member at a checkpoint", "[sweep]") {
  for (const int sig : {SIGINT, SIGTERM}) {
    test::TempDir dir;
    const std::string file = sweep_file(dir, "three.toml", "");
    const std::string out = dir / "out";
    const pid_t pid = test::spawn({"sweep", file, "--out", out, "--jobs", "2"});
    // Both members of the first two have a checkpoint past compression, so both are running.
    const auto both_running = [&] {
      for (const char* m : {"cell_a", "cell_b"})
        if (!fs::exists(out + "/" + m + "/checkpoints/ckpt_000000028715_p2.h5")) return false;
      return true;
    };
    for (int wait = 0; wait < 3000 && !both_running(); ++wait)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    REQUIRE(both_running());
    REQUIRE(kill(pid, sig) == 0);
    int status = 0;
    REQUIRE(waitpid(pid, &status, 0) == pid);
    INFO("signal " << sig);
    // The sweep returns, with status 0 as a stopped run does, only once its members have
    // stopped: nothing is left running or locked.
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
    const std::string st = test::run_cli({"sweep", out, "--status"}).out;
    INFO(st);
    CHECK(st.find("running") == std::string::npos);
    CHECK(st.find("interrupted") == std::string::npos);
    CHECK(st.find("stopped = 2") != std::string::npos);
    CHECK(!fs::exists(out + "/cell_c/events.jsonl"));  // not started after the signal
    for (const char* m : {"cell_a", "cell_b"}) {
      const auto events = check_event_log(test::read_text(out + "/" + m + "/events.jsonl")).events;
      REQUIRE(events.size() >= 2);
      CHECK(events.back().type == "stopped");
      CHECK(events[events.size() - 2].type == "checkpoint_written");
      CHECK(events[events.size() - 2].step == events.back().step);
    }
  }
}

TEST_CASE("relaxation windows: a run that ends half a step before its until keeps its last window",
          "[sweep]") {
  // tests/data/sweep's cells, sheared from 1 s to until = 1.5 s: the nearest step ends at
  // t = 1.499983679744584 s (dt = 4.35308e-5 s), 1.6e-5 s short, more than 1e-6 of a window.
  const double dt = 4.35308e-5, end = 1.499983679744584;
  CHECK(relaxation_windows(1.0, 0.25, end, dt) == 2);
  CHECK(relaxation_windows(1.0, 0.5, end, dt) == 1);
  CHECK(relaxation_windows(1.0, 0.5, 2.50002, dt) == 3);
  // A window that ends more than a step after the run is not whole.
  CHECK(relaxation_windows(1.0, 0.25, 1.5 - 2 * dt, dt) == 1);
  CHECK(relaxation_windows(1.0, 0.25, 0.9, dt) == 0);
}
