// Stop and resume, by choice or by crash: the resumed run is the run that never stopped
// (SPEC.md §3.2, §4).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <map>
#include <thread>

#include "checkpoint.hpp"
#include "event_log.hpp"
#include "hdf5_file.hpp"
#include "test_support.hpp"

using namespace shearcell;
namespace fs = std::filesystem;

namespace {

const std::string kCell = test::source_path("tests/data/small_cell.toml");

// checkpoint file -> state hash, as the run's event log records them.
std::map<std::string, std::string> logged_checkpoints(const std::string& dir) {
  std::map<std::string, std::string> out;
  for (const EventLine& e : check_event_log(test::read_text(dir + "/events.jsonl")).events) {
    if (e.type != "checkpoint_written") continue;
    const auto at = e.payload.find("checkpoints/");
    out[e.payload.substr(at, e.payload.find('"', at) - at)] = e.state_hash;
  }
  return out;
}

std::vector<std::string> names_in(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// Same checkpoints (names and hashes), byte-identical frame segments and final state.
void require_same_run(const std::string& a, const std::string& b) {
  CHECK(logged_checkpoints(a) == logged_checkpoints(b));
  CHECK(names_in(a + "/checkpoints") == names_in(b + "/checkpoints"));
  const auto frames = names_in(a + "/frames");
  REQUIRE(frames.size() > 10);
  CHECK(names_in(b + "/frames") == frames);
  for (const std::string& f : frames) {
    INFO(f);
    CHECK(test::read_text(a + "/frames/" + f) == test::read_text(b + "/frames/" + f));
  }
  CHECK(test::read_text(a + "/final_state.csv") == test::read_text(b + "/final_state.csv"));
}

using test::spawn;

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

}  // namespace

TEST_CASE("a run stopped halfway and resumed on another thread count is the run that never stopped",
          "[resume]") {
  test::TempDir dir;
  REQUIRE(test::run_cli({"run", kCell, "--out", dir / "whole", "--threads", "2"}).status == 0);
  REQUIRE(test::run_cli({"run", kCell, "--out", dir / "halves", "--until", "1.5", "--threads", "1"})
              .status == 0);
  const auto r = test::run_cli({"resume", dir / "halves", "--until", "3.0", "--threads", "2"});
  REQUIRE(r.status == 0);
  const std::string whole_hash = logged_checkpoints(dir / "whole").rbegin()->second;
  CHECK(test::output_value(r.out, "state_hash") == whole_hash);
  require_same_run(dir / "whole", dir / "halves");
  // Resuming a finished run says so, changes nothing and exits 0.
  const std::string log_before = test::read_text(dir / "halves/events.jsonl");
  const auto again = test::run_cli({"resume", dir / "halves"});
  CHECK(again.status == 0);
  CHECK(again.err.find("nothing to do") != std::string::npos);
  CHECK(test::read_text(dir / "halves/events.jsonl") == log_before);
}

TEST_CASE("a gear5 run stopped halfway and resumed is the run that never stopped", "[resume]") {
  // The predictor-corrector's higher derivatives are state: the checkpoint must carry them.
  test::TempDir dir;
  const std::vector<std::string> gear = {"--set", "time.integrator=gear5", "--set",
                                         "shear.until=2.0"};
  auto args = [&](std::vector<std::string> a) {
    a.insert(a.end(), gear.begin(), gear.end());
    return a;
  };
  REQUIRE(test::run_cli(args({"run", kCell, "--out", dir / "whole"})).status == 0);
  REQUIRE(test::run_cli(args({"run", kCell, "--out", dir / "halves", "--until", "1.25"})).status ==
          0);
  REQUIRE(test::run_cli({"resume", dir / "halves", "--until", "2.0"}).status == 0);
  CHECK(logged_checkpoints(dir / "whole") == logged_checkpoints(dir / "halves"));
  CHECK(test::read_text(dir / "whole/final_state.csv") ==
        test::read_text(dir / "halves/final_state.csv"));
  const Checkpoint c =
      read_checkpoint(dir / ("whole/checkpoints/" + names_in(dir / "whole/checkpoints").back()));
  CHECK(c.state.disks.gear.size() == 12 * c.props.size());
}

// SIGKILLs at seeded moments timed by the run's progress, inside writes too: ctest
// kill_stress (tools/kill_stress.py).

TEST_CASE("SIGTERM and SIGINT stop a run cleanly with a checkpoint, and resume goes on identically",
          "[resume][signals]") {
  test::TempDir dir;
  REQUIRE(test::run_cli({"run", kCell, "--out", dir / "whole"}).status == 0);
  for (const int sig : {SIGTERM, SIGINT}) {
    const std::string run = dir / (sig == SIGTERM ? "term" : "int");
    const pid_t pid = spawn({"run", kCell, "--out", run, "--set", "output.checkpoint_every=0"});
    // Mid-run: after its first checkpoint, well before its end (about a second later).
    for (int wait = 0; wait < 1000 && !fs::exists(run + "/checkpoints/ckpt_000000000000_p1.h5");
         ++wait)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    kill(pid, sig);
    CHECK(wait_exit(pid) == 0);
    const auto events = check_event_log(test::read_text(run + "/events.jsonl")).events;
    REQUIRE(events.size() >= 2);
    CHECK(events.back().type == "stopped");
    CHECK(events[events.size() - 2].type == "checkpoint_written");
    CHECK_FALSE(fs::exists(run + "/final_state.csv"));
    const auto r = test::run_cli({"resume", run});
    REQUIRE(r.status == 0);
    CHECK(test::output_value(r.out, "state_hash") ==
          logged_checkpoints(dir / "whole").rbegin()->second);
    CHECK(test::read_text(run + "/final_state.csv") ==
          test::read_text(dir / "whole/final_state.csv"));
  }
}

TEST_CASE("a damaged newest checkpoint is reported and the previous one is used", "[resume]") {
  test::TempDir dir;
  REQUIRE(test::run_cli({"run", kCell, "--out", dir / "whole"}).status == 0);
  const std::string final_hash = logged_checkpoints(dir / "whole").rbegin()->second;
  for (const char* damage : {"truncated", "one byte flipped", "one value changed"}) {
    SECTION(damage) {
      const std::string run = dir / "damaged";
      REQUIRE(test::run_cli({"run", kCell, "--out", run, "--until", "2.0"}).status == 0);
      const auto ckpts = names_in(run + "/checkpoints");
      const std::string newest = run + "/checkpoints/" + ckpts.back();
      const auto size = fs::file_size(newest);
      if (std::string(damage) == "truncated") {
        fs::resize_file(newest, size / 2);
      } else if (std::string(damage) == "one value changed") {
        // Rewritten with valid HDF5 checksums: only the state hash recomputed on read sees it.
        test::rewrite_double(newest, "/state/disks/velocity", 101, 1.0 + 1e-9);
        CHECK_THROWS_WITH(read_checkpoint(newest), Catch::Contains("does not match the recorded"));
      } else {
        // One bit in the middle of the stored (compressed) positions.
        haddr_t addr = 0;
        hsize_t chunk_bytes = 0;
        {
          const Hdf5File f = Hdf5File::open_read(newest);
          H5Id ds(H5Dopen2(f.id(), "/state/disks/position", H5P_DEFAULT), H5Dclose);
          hsize_t offset[2];
          unsigned mask = 0;
          H5Id space(H5Dget_space(ds.get()), H5Sclose);
          REQUIRE(H5Dget_chunk_info(ds.get(), space.get(), 0, offset, &mask, &addr, &chunk_bytes) >=
                  0);
        }
        std::string bytes = test::read_text(newest);
        const std::size_t at = static_cast<std::size_t>(addr + chunk_bytes / 2);
        bytes[at] = static_cast<char>(bytes[at] ^ 0x10);
        test::write_text(newest, bytes);
      }
      CHECK_THROWS_AS(read_checkpoint(newest), CheckpointError);
      const auto r = test::run_cli({"resume", run, "--until", "3.0"});
      INFO(r.err);
      REQUIRE(r.status == 0);
      CHECK(r.err.find("skipping") != std::string::npos);
      CHECK(r.err.find(ckpts.back()) != std::string::npos);
      CHECK(fs::exists(newest + ".bad"));  // set aside, not used again
      CHECK(test::output_value(r.out, "state_hash") == final_hash);
      CHECK(test::read_text(run + "/final_state.csv") ==
            test::read_text(dir / "whole/final_state.csv"));
    }
  }
}

TEST_CASE("a crash during a checkpoint write leaves only a temporary file, which resume ignores",
          "[resume][crash]") {
  test::TempDir dir;
  REQUIRE(test::run_cli({"run", kCell, "--out", dir / "whole"}).status == 0);
  const std::string run = dir / "run";
  REQUIRE(test::run_cli({"run", kCell, "--out", run, "--until", "1.5"}).status == 0);
  // What a write cut short leaves: the next checkpoint's temporary name, half written,
  // and the open frame segment. Final names are only ever whole files.
  const auto ckpts = names_in(run + "/checkpoints");
  const std::string whole_file = test::read_text(run + "/checkpoints/" + ckpts.back());
  test::write_text(run + "/checkpoints/ckpt_000000040000_p2.h5.tmp",
                   whole_file.substr(0, whole_file.size() / 3));
  test::write_text(run + "/frames/segment_000000040000.h5.part", "partial");
  const auto r = test::run_cli({"resume", run, "--until", "3.0"});
  REQUIRE(r.status == 0);
  CHECK_FALSE(fs::exists(run + "/checkpoints/ckpt_000000040000_p2.h5.tmp"));
  CHECK_FALSE(fs::exists(run + "/frames/segment_000000040000.h5.part"));
  require_same_run(dir / "whole", run);
}

TEST_CASE("an edited event line breaks the hash chain and is reported", "[resume]") {
  test::TempDir dir;
  REQUIRE(test::run_cli({"run", kCell, "--out", dir / "run", "--until", "0.5"}).status == 0);
  CHECK(test::run_cli({"log", dir / "run"}).status == 0);
  std::string log = test::read_text(dir / "run/events.jsonl");
  const auto at = log.find("\"phase\":\"compress\"");
  REQUIRE(at != std::string::npos);
  log.replace(at, 18, "\"phase\":\"compresS\"");
  test::write_text(dir / "run/events.jsonl", log);
  const auto r = test::run_cli({"log", dir / "run"});
  CHECK(r.status == 1);
  CHECK(r.out.find("breaks the hash chain") != std::string::npos);
  CHECK_FALSE(check_event_log(log).error.empty());
  // No crash edits a line in the middle: resume refuses, naming the file, and changes nothing.
  const auto res = test::run_cli({"resume", dir / "run", "--until", "0.6"});
  CHECK(res.status == 2);
  CHECK(res.err.find("events.jsonl") != std::string::npos);
  CHECK(res.err.find("not what a crash leaves") != std::string::npos);
  CHECK(test::read_text(dir / "run/events.jsonl") == log);
  // Nor one that changes the head: the log's end no longer agrees with it.
  std::string head = test::read_text(dir / "run/events.head");
  log.replace(at, 18, "\"phase\":\"compress\"");  // the log whole again
  test::write_text(dir / "run/events.jsonl", log);
  REQUIRE(test::run_cli({"log", dir / "run"}).status == 0);
  head[head.find("\"seq\":") + 6] = head[head.find("\"seq\":") + 6] == '1' ? '2' : '1';
  test::write_text(dir / "run/events.head", head);
  const auto h = test::run_cli({"resume", dir / "run", "--until", "0.6"});
  CHECK(h.status == 2);
  CHECK(h.err.find("events.head") != std::string::npos);
}

TEST_CASE("resume refuses what is not a resumable run with status 2 and changes nothing",
          "[resume][input]") {
  test::TempDir dir;
  SECTION("missing directory") {
    const auto r = test::run_cli({"resume", dir / "nope"});
    CHECK(r.status == 2);
    CHECK(r.err.find("no such run directory") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "nope"));
  }
  SECTION("a directory that is not a run") {
    fs::create_directories(dir / "other");
    test::write_text(dir / "other/notes.txt", "hello");
    const auto r = test::run_cli({"resume", dir / "other"});
    CHECK(r.status == 2);
    CHECK(r.err.find("not a shearcell run directory") != std::string::npos);
    CHECK(names_in(dir / "other") == std::vector<std::string>{"notes.txt"});
  }
  SECTION("a changed config.toml, or an --until before the newest checkpoint") {
    REQUIRE(test::run_cli({"run", kCell, "--out", dir / "run", "--until", "0.5"}).status == 0);
    const std::string log_before = test::read_text(dir / "run/events.jsonl");
    const auto early = test::run_cli({"resume", dir / "run", "--until", "0.3"});
    CHECK(early.status == 2);
    CHECK(early.err.find("is before the newest checkpoint") != std::string::npos);
    const std::string toml = test::read_text(dir / "run/config.toml");
    test::write_text(dir / "run/config.toml", toml + "\n# an edit\n");
    const auto edited = test::run_cli({"resume", dir / "run", "--until", "1.0"});
    CHECK(edited.status == 2);
    CHECK(edited.err.find("differs from the config the run was started with") != std::string::npos);
    CHECK(test::read_text(dir / "run/events.jsonl") == log_before);
    CHECK(names_in(dir / "run/checkpoints").back().find(".bad") == std::string::npos);
  }
  SECTION("a checkpoint of an incompatible format version") {
    REQUIRE(test::run_cli({"run", kCell, "--out", dir / "run", "--until", "0.5"}).status == 0);
    for (const auto& name : names_in(dir / "run/checkpoints")) {
      Hdf5File f = Hdf5File::open_write(dir / ("run/checkpoints/" + name));
      H5Adelete(f.id(), "format_version");
      f.attr("/", "format_version", std::uint64_t{99});
      f.close();
    }
    const std::string log_before = test::read_text(dir / "run/events.jsonl");
    const auto r = test::run_cli({"resume", dir / "run", "--until", "1.0"});
    CHECK(r.status == 2);
    CHECK(r.err.find("format version 99") != std::string::npos);
    CHECK(test::read_text(dir / "run/events.jsonl") == log_before);
  }
}

TEST_CASE("a run that crashed right after its first checkpoint keeps its first frame on resume",
          "[resume]") {
  test::TempDir dir;
  REQUIRE(test::run_cli({"run", kCell, "--out", dir / "whole", "--until", "1.0"}).status == 0);
  // The directory as a crash just after the step-0 checkpoint leaves it: the log up to that
  // checkpoint's event, no later checkpoint, the open segment a .part file.
  const std::string crashed = dir / "crashed";
  REQUIRE(test::run_cli({"run", kCell, "--out", crashed, "--until", "1.0"}).status == 0);
  const auto events = check_event_log(test::read_text(crashed + "/events.jsonl")).events;
  std::string kept;
  std::uint64_t last_seq = 0;
  for (const EventLine& e : events) {
    kept += e.text + "\n";
    last_seq = e.seq;
    if (e.type == "checkpoint_written") break;
  }
  test::write_text(crashed + "/events.jsonl", kept);
  // ... and its head as that moment left it (replaced after each append).
  const std::string last_line = kept.substr(kept.rfind('\n', kept.size() - 2) + 1);
  test::write_text(crashed + "/events.head",
                   "{\"seq\":" + std::to_string(last_seq) + ",\"hash\":\"" +
                       line_hash(last_line.substr(0, last_line.size() - 1)) + "\"}\n");
  for (const auto& name : names_in(crashed + "/checkpoints"))
    if (name != "ckpt_000000000000_p1.h5") fs::remove(crashed + "/checkpoints/" + name);
  const auto segments = names_in(crashed + "/frames");
  REQUIRE(segments.size() > 2);
  REQUIRE(segments[0] == "segment_000000000000.h5");
  fs::rename(crashed + "/frames/" + segments[1], crashed + "/frames/" + segments[1] + ".part");
  for (std::size_t k = 2; k < segments.size(); ++k) fs::remove(crashed + "/frames/" + segments[k]);
  fs::remove(crashed + "/final_state.csv");
  REQUIRE(test::run_cli({"resume", crashed}).status == 0);
  CHECK(names_in(crashed + "/frames") == names_in(dir / "whole/frames"));
  CHECK(test::read_text(crashed + "/frames/segment_000000000000.h5") ==
        test::read_text(dir / "whole/frames/segment_000000000000.h5"));
  CHECK(logged_checkpoints(crashed) == logged_checkpoints(dir / "whole"));
}

TEST_CASE(
    "a run killed halfway through an event line: resume cuts the line, logs resumed and "
    "parameter_changed, and ends as the run that never stopped",
    "[resume][crash]") {
  test::TempDir dir;
  const std::string every = "output.checkpoint_every=0.1";
  REQUIRE(test::run_cli({"run", kCell, "--out", dir / "whole", "--until", "1.6", "--set", every})
              .status == 0);
  const std::string run = dir / "killed";
  // shearcell_faults pauses inside its 14th event write, half a line written: the event of
  // the checkpoint at t = 0.9 s, after 4 phase events and 9 checkpoints. The test kills it there.
  const std::string marker = dir / "paused";
  setenv("SHEARCELL_FAULT", "event.half_written:14", 1);
  setenv("SHEARCELL_FAULT_MARKER", marker.c_str(), 1);
  const pid_t pid = spawn({"run", kCell, "--out", run, "--until", "1.5", "--set", every},
                          SHEARCELL_FAULTS_BINARY);
  unsetenv("SHEARCELL_FAULT");
  unsetenv("SHEARCELL_FAULT_MARKER");
  for (int wait = 0; wait < 3000 && !fs::exists(marker); ++wait)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  REQUIRE(fs::exists(marker));
  kill(pid, SIGKILL);
  CHECK(wait_exit(pid) == -SIGKILL);
  const std::string cut = test::read_text(run + "/events.jsonl");
  const LogCheck before = check_event_log(cut);
  CHECK(before.events.size() == 13);
  CHECK(before.error.find("incomplete") != std::string::npos);  // the half line

  const auto r = test::run_cli({"resume", run, "--until", "1.6"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.err.find("resumed after an interrupted run") != std::string::npos);
  const LogCheck after = check_event_log(test::read_text(run + "/events.jsonl"));
  CHECK(after.error.empty());  // the half line is gone, the chain whole
  std::size_t resumed = 0;
  for (std::size_t k = 0; k < after.events.size(); ++k) {
    if (k < before.events.size() && after.events[k].type != "checkpoint_written")
      CHECK(after.events[k].text == before.events[k].text);  // what was whole is kept as it was
    if (after.events[k].type != "resumed") continue;
    ++resumed;
    const EventLine& e = after.events[k];
    CHECK(e.payload.find("\"after_crash\":true") != std::string::npos);
    REQUIRE(k + 1 < after.events.size());
    const EventLine& changed = after.events[k + 1];
    CHECK(changed.type == "parameter_changed");
    CHECK(changed.payload.find("\"key\":\"until_s\"") != std::string::npos);
    CHECK(changed.payload.find("\"from\":1.5") != std::string::npos);
    CHECK(changed.payload.find("\"to\":1.6") != std::string::npos);
    CHECK(changed.step == e.step);
  }
  CHECK(resumed == 1);
  CHECK(after.events.back().type == "run_finished");
  CHECK(test::output_value(r.out, "state_hash") ==
        logged_checkpoints(dir / "whole").rbegin()->second);
  require_same_run(dir / "whole", run);
}
